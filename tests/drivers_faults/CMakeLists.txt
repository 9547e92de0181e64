add_executable(test_faults test_faults.cpp)
target_link_libraries(test_faults PRIVATE poise::faults poise::alloc_counter GTest::gtest_main
  poise::warnings)
gtest_discover_tests(test_faults DISCOVERY_TIMEOUT 30)
