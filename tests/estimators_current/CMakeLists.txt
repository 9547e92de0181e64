# Tests of counts → amps (the calibration's one mapping) → torque, calibration, saturation and the standing baseline.
add_executable(test_estimators_current test_current_converter.cpp test_standing_baseline.cpp
               test_channel_calibration.cpp)
target_link_libraries(test_estimators_current PRIVATE poise::est_current poise::alloc_counter
                      GTest::gtest_main poise::warnings)
gtest_discover_tests(test_estimators_current)
