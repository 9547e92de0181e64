# The board's real firmware image in simavr's ATmega2560 (tools/avr_board/avr_board.hpp):
# for the firmware tests (tests/avr_board) and `poise-emu --firmware`. Only where Debian's
# libsimavr-dev is installed and the image itself is built (gcc-avr).
find_path(POISE_SIMAVR_INCLUDE sim_avr.h PATH_SUFFIXES simavr)
find_library(POISE_SIMAVR_LIB simavr)
if(POISE_SIMAVR_INCLUDE AND POISE_SIMAVR_LIB AND TARGET poise-firmware)
  add_library(poise_avr_board STATIC avr_board.cpp)
  add_library(poise::avr_board ALIAS poise_avr_board)
  target_include_directories(poise_avr_board SYSTEM PRIVATE ${POISE_SIMAVR_INCLUDE})
  target_link_libraries(poise_avr_board PUBLIC Threads::Threads
                        PRIVATE ${POISE_SIMAVR_LIB} poise::firmware_logic poise::warnings)
  add_dependencies(poise_avr_board poise-firmware)
  # Frame rate and jitter of the image at real time, as the host sees it (JSON).
  add_executable(poise-avr-timing frame_timing.cpp)
  target_link_libraries(poise-avr-timing PRIVATE poise::avr_board poise::current_board
                        poise::emu_devices poise::rt_tools poise::warnings)
  set(POISE_FIRMWARE_ELF ${CMAKE_BINARY_DIR}/firmware/poise-current-board.elf
      CACHE INTERNAL "the board's firmware image")
else()
  message(STATUS "poise_avr_board: not built (needs libsimavr-dev and gcc-avr)")
endif()
