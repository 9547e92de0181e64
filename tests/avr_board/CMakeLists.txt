# The board's real firmware image in simavr (tools/avr_board), read by the host's parsers.
if(TARGET poise::avr_board)
  add_executable(poise_avr_board_tests test_avr_board.cpp)
  target_link_libraries(poise_avr_board_tests PRIVATE poise::avr_board poise::current_board
                        poise::firmware_logic GTest::gtest_main poise::warnings)
  target_compile_definitions(poise_avr_board_tests PRIVATE
                             POISE_FIRMWARE_ELF="${POISE_FIRMWARE_ELF}")
  gtest_discover_tests(poise_avr_board_tests DISCOVERY_TIMEOUT 30)
endif()
