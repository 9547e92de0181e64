# poise-export: recordings as MCAP with ROS 2 message schemas (its own MCAP writer: Debian 12
# packages none). recording_robot: the robot a recording was made with, for poise-plot too.
add_library(poise_recording_robot STATIC recording_robot.cpp)
target_link_libraries(poise_recording_robot PUBLIC poise::rt PRIVATE poise_poised_setup
  poise_model poise::warnings)

add_library(poise_mcap STATIC mcap_writer.cpp ros2_export.cpp)
target_sources(poise_mcap PRIVATE cdr_writer.hpp)
target_link_libraries(poise_mcap PUBLIC poise::rt poise::driver_io poise::pipeline poise_telemetry_types
  PRIVATE poise::warnings)

add_executable(poise-export export_main.cpp)
target_link_libraries(poise-export PRIVATE poise_mcap poise_recording_robot poise_poised_setup
  poise_telemetry_fill poise::pipeline poise::rt_tools poise::warnings)
