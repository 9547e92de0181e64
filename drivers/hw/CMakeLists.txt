# HwRobot: the real robot behind RobotIo (current board, IMU, SSC-32 or Dynamixel), from YAML.
add_library(poise_hw_robot STATIC hw_robot_config.cpp hw_robot.cpp link_health.cpp)
add_library(poise::hw_robot ALIAS poise_hw_robot)
target_link_libraries(poise_hw_robot
  PUBLIC poise::current_board poise::imu poise::ssc32 poise::dynamixel poise::serial
         poise::driver_io poise::rt poise::model
  PRIVATE poise::yaml_fields poise::warnings)

if(POISE_WITH_BENCH)
  target_sources(poise-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench_hw_parsers.cpp)
  target_link_libraries(poise-bench PRIVATE poise_hw_robot)
endif()
