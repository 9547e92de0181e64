# Device emulators on pseudo-terminals (current-sense board running the firmware's protocol
# code, SSC-32, Dynamixel chain): used by tests/drivers_hw, and by poise-emu, which serves the
# simulated robot through them (only with POISE_WITH_SIM).
add_library(poise_emu_devices INTERFACE)
add_library(poise::emu_devices ALIAS poise_emu_devices)
target_link_libraries(poise_emu_devices INTERFACE poise::firmware_logic poise::dynamixel
                      Threads::Threads util)

if(POISE_WITH_SIM)
  add_executable(poise-emu poise_emu.cpp)
  target_link_libraries(poise-emu PRIVATE poise::emu_devices poise::sim poise::rt_tools
                        poise::imu yaml-cpp poise::warnings)
  if(TARGET poise::avr_board)  # --firmware: the board's image in simavr
    target_link_libraries(poise-emu PRIVATE poise::avr_board)
    target_compile_definitions(poise-emu PRIVATE POISE_HAVE_AVR_BOARD)
  endif()
endif()
