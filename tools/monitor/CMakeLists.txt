# poise-monitor (the telemetry subscriber) and poise-telemetry-demo (a fake 1 kHz loop that
# feeds the publisher, for measurements and the cross-process tests).
add_library(poise_monitor_lib STATIC
  cycle_csv_writer.cpp
  live_labels.cpp
  monitor_options.cpp
  monitor_view.cpp)
target_sources(poise_monitor_lib PRIVATE monitor_state.hpp)
target_link_libraries(poise_monitor_lib PUBLIC poise::telemetry_sub poise::push_labels
  PRIVATE poise::rt_tools poise::warnings)

add_executable(poise-monitor monitor_main.cpp)
target_link_libraries(poise-monitor PRIVATE poise_monitor_lib poise::rt_tools poise::warnings)

add_library(poise_telemetry_demo_record STATIC demo_record.cpp)
target_link_libraries(poise_telemetry_demo_record PUBLIC poise_telemetry_types
  PRIVATE poise::est_current poise::warnings)

add_executable(poise-telemetry-demo demo_main.cpp)
target_link_libraries(poise-telemetry-demo PRIVATE poise::telemetry poise_telemetry_demo_record
  poise::rt_tools
  poise::warnings)
