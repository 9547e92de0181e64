# The simulated TigerBot (MuJoCo): servo, supply-current, sensing-chain and IMU models, pushes,
# and SimRobot behind poise::RobotIo. Only with POISE_WITH_SIM: the robot's build has no MuJoCo.

# The simulator's seeded noise, header-only and without MuJoCo: also drawn by the fault
# injector (drivers/faults), which every build has.
add_library(poise_sim_rng INTERFACE)
add_library(poise::sim_rng ALIAS poise_sim_rng)
target_sources(poise_sim_rng PRIVATE sim_rng.hpp)

if(POISE_WITH_SIM)
  find_package(mujoco REQUIRED)
  add_library(poise_sim STATIC
    base_swing.cpp
    imu_model.cpp
    push_spec.cpp
    robot_yaml.cpp
    rs1270_servo.cpp
    sensing_chain.cpp
    sim_config.cpp
    sim_mjcf.cpp
    sim_robot.cpp)
  add_library(poise::sim ALIAS poise_sim)
  target_sources(poise_sim PRIVATE supply_current.hpp)
  target_link_libraries(poise_sim PUBLIC poise::driver_io poise::rt poise::model poise::sim_rng
                        mujoco::mujoco
                        poise::yaml_fields
                        PRIVATE poise::warnings)
  if(POISE_WITH_BENCH)
    target_sources(poise-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench_sim_robot.cpp)
    target_link_libraries(poise-bench PRIVATE poise_sim)
    target_compile_definitions(poise-bench PRIVATE
                               POISE_SIM_CONFIG="${PROJECT_SOURCE_DIR}/config/sim/tigerbot_sim.yaml")
  endif()
endif()
