add_executable(test_rt
  test_spsc_ring.cpp
  test_mailbox.cpp
  test_latency_histogram.cpp
  test_fixed_rate_loop.cpp
  test_rt_setup.cpp
  test_watchdog.cpp
  test_pipeline.cpp
  test_sensor_health.cpp
  test_yaml_fields.cpp)
target_link_libraries(test_rt PRIVATE poise::rt poise::pipeline poise::rt_tools poise::yaml_fields poise::alloc_counter GTest::gtest_main
  poise::warnings)
gtest_discover_tests(test_rt DISCOVERY_TIMEOUT 30)
