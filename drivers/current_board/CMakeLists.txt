# The Arduino Mega current-sense board: legacy and framed parsers, and the serial driver.
add_library(poise_current_board STATIC legacy_parser.cpp framed_parser.cpp current_board.cpp)
add_library(poise::current_board ALIAS poise_current_board)
target_link_libraries(poise_current_board PUBLIC poise::serial poise::driver_io poise::rt
                      poise::firmware_logic poise::imu
                      PRIVATE poise::warnings)
