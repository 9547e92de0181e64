# The current-sense board's firmware. Its protocol and sampling logic are freestanding
# headers (C++11, no standard library) shared with the host: poise::firmware_logic. The AVR
# image itself is built only where Debian's gcc-avr is installed.
add_library(poise_firmware_logic INTERFACE)
add_library(poise::firmware_logic ALIAS poise_firmware_logic)

find_program(POISE_AVR_GXX avr-g++)
find_program(POISE_AVR_OBJCOPY avr-objcopy)
find_program(POISE_AVR_SIZE avr-size)
if(POISE_AVR_GXX AND POISE_AVR_OBJCOPY AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main_avr.cpp)
  set(fw_elf ${CMAKE_BINARY_DIR}/firmware/poise-current-board.elf)
  set(fw_hex ${CMAKE_BINARY_DIR}/firmware/poise-current-board.hex)
  file(GLOB fw_headers ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp)
  add_custom_command(
    OUTPUT ${fw_hex}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/firmware
    COMMAND ${POISE_AVR_GXX} -mmcu=atmega2560 -DF_CPU=16000000UL -std=gnu++11 -Os -Wall
            -Wextra -Werror -fno-exceptions -fno-rtti -ffunction-sections -fdata-sections
            -Wl,--gc-sections -I${POISE_INCLUDE_ROOT}/poise_firmware_logic
            ${CMAKE_CURRENT_SOURCE_DIR}/main_avr.cpp -o ${fw_elf}
    COMMAND ${POISE_AVR_OBJCOPY} -O ihex -R .eeprom ${fw_elf} ${fw_hex}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/main_avr.cpp ${fw_headers}
    COMMENT "Building the current-sense board firmware (ATmega2560)")
  add_custom_target(poise-firmware ALL DEPENDS ${fw_hex})
endif()
