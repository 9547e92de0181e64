# The labels file's reader and writer, and poise-monitor's live labels (no network).
add_executable(test_tools_labels test_push_labels.cpp test_live_labels.cpp)
target_link_libraries(test_tools_labels PRIVATE poise::push_labels poise_monitor_lib
                      GTest::gtest_main poise::warnings)
gtest_discover_tests(test_tools_labels DISCOVERY_TIMEOUT 30)
