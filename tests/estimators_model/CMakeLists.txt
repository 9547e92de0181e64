# Tests of the robot description and the in-loop robot model (estimators/model/).
set(_model_test_defs POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

foreach(t test_robot_model_load test_leg_kinematics test_gravity)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE poise::model poise_model_checks poise::alloc_counter
                        GTest::gtest_main poise::warnings)
  target_compile_definitions(${t} PRIVATE ${_model_test_defs})
  gtest_discover_tests(${t})
endforeach()

find_package(nlohmann_json REQUIRED)
add_executable(test_poise_model_cli test_poise_model_cli.cpp)
target_link_libraries(test_poise_model_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json
                      poise::warnings)
target_compile_definitions(test_poise_model_cli PRIVATE ${_model_test_defs}
                           POISE_MODEL_EXE="$<TARGET_FILE:poise-model>")
add_dependencies(test_poise_model_cli poise-model)
gtest_discover_tests(test_poise_model_cli)

if(POISE_WITH_SIM)
  find_package(mujoco REQUIRED)
  target_compile_definitions(test_poise_model_cli PRIVATE POISE_MODEL_WITH_MUJOCO)
  foreach(t test_tigerbot_urdf_mujoco test_model_vs_mujoco)
    add_executable(${t} ${t}.cpp)
    target_link_libraries(${t} PRIVATE poise::model poise_model_mujoco_checks mujoco::mujoco
                          GTest::gtest_main poise::warnings)
    target_compile_definitions(${t} PRIVATE ${_model_test_defs})
    gtest_discover_tests(${t})
  endforeach()
endif()
