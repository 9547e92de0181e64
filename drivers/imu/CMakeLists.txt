# ITG-3200 + ADXL345 IMU over Linux i2c-dev (and the scaling shared with the serial IMU).
add_library(poise_imu STATIC linux_i2c_bus.cpp itg3200_adxl345.cpp i2c_imu.cpp)
add_library(poise::imu ALIAS poise_imu)
target_link_libraries(poise_imu PUBLIC poise::serial poise::driver_io poise::rt
                      PRIVATE poise::warnings)
