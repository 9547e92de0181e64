# The balance policy: pose table, response laws, state machine, limiter, controllers.

add_library(poise_policy STATIC
  balance_state_machine.cpp
  body_feedback.cpp
  capture_step.cpp
  damped_law.cpp
  imu_pd_controller.cpp
  joint_limiter.cpp
  make_controller.cpp
  mult_law.cpp
  pelvis_shift.cpp
  policy_config.cpp
  policy_joints.cpp
  pose_controller.cpp
  push_height.cpp
  pose_table.cpp
  response_law.cpp
  step_table.cpp)
add_library(poise::policy ALIAS poise_policy)
target_sources(poise_policy PRIVATE imu_axes.hpp)
target_link_libraries(poise_policy
  PUBLIC poise::rt poise::model poise::driver_io poise::estimate poise::policy_output
  PRIVATE poise::yaml_fields poise::warnings)

if(POISE_WITH_BENCH)
  target_sources(poise-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench_policy.cpp)
  target_link_libraries(poise-bench PRIVATE poise_policy)
  target_compile_definitions(poise-bench PRIVATE
                             POISE_POLICY_CONFIG="${PROJECT_SOURCE_DIR}/config/policy/poise.yaml"
                             POISE_STEP_TABLE="${PROJECT_SOURCE_DIR}/config/policy/step_table.yaml")
endif()

# The policy's output (PolicyOutput) and the stage interface the pipeline calls: shared
# vocabulary, so the pipeline depends on these headers, not on the policy.
add_library(poise_policy_output INTERFACE)
add_library(poise::policy_output ALIAS poise_policy_output)
target_sources(poise_policy_output PRIVATE policy_names.hpp policy_output.hpp policy_stage.hpp transition_log.hpp)
target_link_libraries(poise_policy_output INTERFACE poise::estimate poise::driver_io)
