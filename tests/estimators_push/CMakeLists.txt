# Tests of the push estimator, the IMU-only detector, the classifiers and the estimator config,
# on synthetic sensor frames (tests that run on the simulated robot are in tests/tools_campaign).
add_executable(test_estimators_push_config test_estimator_config.cpp test_lda_classifier.cpp
               test_imu_only_detector.cpp)
target_link_libraries(test_estimators_push_config PRIVATE poise::est_push_config
                      poise::alloc_counter GTest::gtest_main poise::warnings)
target_compile_definitions(test_estimators_push_config PRIVATE
                           POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_estimators_push_config)

if(TARGET poise::est_push)
  add_executable(test_estimators_push test_push_estimator.cpp)
  target_link_libraries(test_estimators_push PRIVATE poise::est_push poise::alloc_counter
                        GTest::gtest_main poise::warnings)
  target_compile_definitions(test_estimators_push PRIVATE POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_estimators_push)
endif()
