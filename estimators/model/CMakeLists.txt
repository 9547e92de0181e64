# The in-loop robot model: URDF + robot YAML → kinematics, IK, COM, gravity torque.
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

add_library(poise_model
  dh_table.cpp
  gravity.cpp
  inertial_torque.cpp
  kinematics.cpp
  leg_ik.cpp
  mjcf_export.cpp
  robot_model.cpp
)
add_library(poise::model ALIAS poise_model)
target_link_libraries(poise_model
  PUBLIC Eigen3::Eigen poise::rt poise::driver_io
  PRIVATE PkgConfig::URDFDOM poise::yaml_fields poise::warnings)

if(POISE_WITH_BENCH)
  target_sources(poise-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench_model.cpp)
  target_link_libraries(poise-bench PRIVATE poise_model)
  target_compile_definitions(poise-bench PRIVATE
                             POISE_TIGERBOT_YAML="${PROJECT_SOURCE_DIR}/config/robots/tigerbot/tigerbot.yaml")
endif()
