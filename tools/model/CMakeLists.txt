# poise-model: the robot description's summary, self-checks and MuJoCo cross-checks.
add_library(poise_model_checks STATIC model_checks.cpp)
target_link_libraries(poise_model_checks PUBLIC poise::model PRIVATE poise::warnings)

if(POISE_WITH_SIM)
  find_package(mujoco REQUIRED)
  add_library(poise_model_mujoco_checks STATIC mujoco_checks.cpp)
  target_link_libraries(poise_model_mujoco_checks PUBLIC poise::model poise_model_checks
    mujoco::mujoco PRIVATE poise::warnings)
endif()

add_executable(poise-model poise_model.cpp)
target_link_libraries(poise-model PRIVATE poise::model poise_model_checks poise::rt_tools
  poise::warnings)
if(POISE_WITH_SIM)
  target_link_libraries(poise-model PRIVATE poise_model_mujoco_checks)
  target_compile_definitions(poise-model PRIVATE POISE_MODEL_WITH_MUJOCO)
endif()
