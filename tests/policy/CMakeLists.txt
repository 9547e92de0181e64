# Tests of the balance policy (policy/balance/).
add_executable(test_policy
  test_capture_step.cpp
  test_controllers.cpp
  test_limits_property.cpp
  test_policy_config.cpp
  test_pose_table.cpp
  test_push_height.cpp
  test_state_machine.cpp
  test_step_table.cpp)
target_link_libraries(test_policy PRIVATE poise::policy poise::alloc_counter GTest::gtest_main
                      poise::warnings)
target_compile_definitions(test_policy PRIVATE POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_policy)

# poise-stance's search (tools/stance) runs the simulated robot.
if(POISE_WITH_SIM)
  add_executable(test_stance test_stance_search.cpp)
  target_link_libraries(test_stance PRIVATE poise_stance GTest::gtest_main poise::warnings)
  target_compile_definitions(test_stance PRIVATE POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_stance)
endif()

# poise-campaign --sweep impulse with the policy's controllers (tools/campaign/impulse_sweep).
if(TARGET poise::campaign)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(test_policy_sweep test_impulse_sweep.cpp)
  target_link_libraries(test_policy_sweep PRIVATE poise::campaign nlohmann_json::nlohmann_json
                        GTest::gtest_main poise::warnings)
  target_compile_definitions(test_policy_sweep PRIVATE POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             POISE_CAMPAIGN_BIN="$<TARGET_FILE:poise-campaign>")
  add_dependencies(test_policy_sweep poise-campaign)
  gtest_discover_tests(test_policy_sweep DISCOVERY_TIMEOUT 30)
endif()
