# Dynamixel Protocol 2.0 (X-series): packets, CRC, stuffing, and the sync read/write bus driver.
add_library(poise_dynamixel STATIC dxl_protocol.cpp dxl_bus.cpp)
add_library(poise::dynamixel ALIAS poise_dynamixel)
target_link_libraries(poise_dynamixel PUBLIC poise::serial poise::driver_io poise::rt
                      PRIVATE poise::warnings)
