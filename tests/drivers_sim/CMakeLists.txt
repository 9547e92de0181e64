# Tests of the simulated robot (drivers/sim/).
if(POISE_WITH_SIM)
  add_executable(test_drivers_sim
    test_base_swing.cpp
    test_push_spec.cpp
    test_robot_yaml.cpp
    test_sensing_models.cpp
    test_sim_robot.cpp
    test_thesis_patterns.cpp)
  target_link_libraries(test_drivers_sim PRIVATE poise::sim poise::alloc_counter
                        GTest::gtest_main poise::warnings)
  target_compile_definitions(test_drivers_sim PRIVATE
                             POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_drivers_sim DISCOVERY_TIMEOUT 60)
endif()
