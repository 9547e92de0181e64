# Lynxmotion SSC-32 servo controller: calibration, command text, reply parser, driver.
add_library(poise_ssc32 STATIC ssc32_command.cpp ssc32_reply_parser.cpp ssc32.cpp)
add_library(poise::ssc32 ALIAS poise_ssc32)
target_link_libraries(poise_ssc32 PUBLIC poise::serial poise::driver_io poise::rt
                      PRIVATE poise::warnings)
