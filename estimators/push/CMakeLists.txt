# The push estimator (current-based) and the IMU-only baseline detector, their configuration and
# the location classifiers (docs/estimation.md). Needs the robot model (estimators/model) for
# gravity torque.
add_library(poise_est_push_config STATIC estimator_config.cpp lda_classifier.cpp
            logistic_training.cpp rule_classifier.cpp
            imu_only_detector.cpp)
add_library(poise::est_push_config ALIAS poise_est_push_config)
target_sources(poise_est_push_config PRIVATE push_features.hpp fall_test.hpp)
target_link_libraries(poise_est_push_config PUBLIC poise::est_current poise::driver_io poise::rt
                      poise::estimate poise::model
                      Eigen3::Eigen PRIVATE poise::yaml_fields poise::warnings)

if(TARGET poise::model)
  add_library(poise_est_push STATIC push_estimator.cpp)
  add_library(poise::est_push ALIAS poise_est_push)
  target_link_libraries(poise_est_push PUBLIC poise::est_push_config poise::model
                        PRIVATE poise::warnings)
  if(POISE_WITH_BENCH)
    target_sources(poise-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench_push_estimator.cpp)
    target_link_libraries(poise-bench PRIVATE poise_est_push)
    target_compile_definitions(poise-bench PRIVATE
      POISE_ESTIMATOR_YAML="${PROJECT_SOURCE_DIR}/config/estimators/tigerbot_estimator.yaml")
  endif()
endif()

# The estimator's output (Estimate) and the stage interface the pipeline calls: shared
# vocabulary, so the pipeline and the policy depend on these headers, not on the estimator.
add_library(poise_estimate INTERFACE)
add_library(poise::estimate ALIAS poise_estimate)
target_sources(poise_estimate PRIVATE estimate.hpp estimate_names.hpp estimator_stage.hpp tilt_orientation.hpp)
target_link_libraries(poise_estimate INTERFACE poise::driver_io)
