# Hardware drivers: parsers, protocols, and the drivers over real pseudo-terminals.
add_executable(poise_drivers_hw_tests
  test_firmware_logic.cpp
  test_board_parsers.cpp
  test_serial_link.cpp
  test_current_board_pty.cpp
  test_ssc32.cpp
  test_dynamixel.cpp
  test_imu_i2c.cpp
  test_hw_robot.cpp)
target_link_libraries(poise_drivers_hw_tests PRIVATE
  poise::hw_robot poise::current_board poise::ssc32 poise::dynamixel poise::imu poise::serial poise::firmware_logic poise::alloc_counter
  poise::emu_devices GTest::gtest_main poise::warnings)
target_compile_definitions(poise_drivers_hw_tests PRIVATE POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(poise_drivers_hw_tests DISCOVERY_TIMEOUT 30)

# The drivers against the real poise-emu process (the simulated robot over ptys).
if(POISE_WITH_SIM AND TARGET poise-emu)
  add_executable(poise_drivers_hw_emu_tests test_emu_integration.cpp)
  target_link_libraries(poise_drivers_hw_emu_tests PRIVATE poise::hw_robot poise::firmware_logic yaml-cpp
                        GTest::gtest_main poise::warnings)
  target_compile_definitions(poise_drivers_hw_emu_tests PRIVATE
    POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" POISE_EMU_BIN="$<TARGET_FILE:poise-emu>")
  add_dependencies(poise_drivers_hw_emu_tests poise-emu)
  if(TARGET poise::avr_board)  # poise-emu --firmware: the board's image in simavr
    target_compile_definitions(poise_drivers_hw_emu_tests PRIVATE
                               POISE_FIRMWARE_ELF="${POISE_FIRMWARE_ELF}")
  endif()
  gtest_discover_tests(poise_drivers_hw_emu_tests DISCOVERY_TIMEOUT 30)
endif()

# The simulated servos and the SSC-32 driver put the same pulse on every servo.
if(POISE_WITH_SIM)
  add_executable(poise_servo_pulse_tests test_servo_pulse_sim_vs_ssc32.cpp)
  target_link_libraries(poise_servo_pulse_tests PRIVATE poise::hw_robot poise::sim poise::model
                        poise::emu_devices GTest::gtest_main poise::warnings)
  target_compile_definitions(poise_servo_pulse_tests PRIVATE POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(poise_servo_pulse_tests DISCOVERY_TIMEOUT 30)
endif()
