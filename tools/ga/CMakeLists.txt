# poise_ga: the thesis's GA, pagmo2's optimisers on the same problems, evaluation over threads
# and MPI ranks; poise-ga: its command line.
# An offline tool: not in the robot's own build (POISE_WITH_SIM OFF; no pagmo2, TBB or MPI there).
if(NOT POISE_WITH_SIM)
  return()
endif()
find_package(pagmo REQUIRED)
find_package(TBB REQUIRED)
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)

add_library(poise_ga STATIC
  bench_command.cpp
  convergence_trace.cpp
  fitness_plot.cpp
  ga_operators.cpp
  mpi_evaluator.cpp
  pagmo_optimiser.cpp
  plot_command.cpp
  pose_score.cpp
  progress_bar.cpp
  test_function.cpp
  thesis_ga.cpp
  thread_evaluator.cpp)
add_library(poise::ga ALIAS poise_ga)
target_sources(poise_ga PRIVATE batch_evaluator.hpp problem.hpp rng.hpp)
target_link_libraries(poise_ga
  PUBLIC Eigen3::Eigen poise::rt
  PUBLIC poise_mpi
  PRIVATE Pagmo::pagmo TBB::tbb MPI::MPI_CXX nlohmann_json::nlohmann_json poise::rt_tools
          poise::warnings)

# The pose table from the simulator: only where the simulated robot is built.
if(TARGET poise_sim)
  find_package(OpenGL REQUIRED COMPONENTS EGL OpenGL)
  find_package(PNG REQUIRED)
  find_package(mujoco REQUIRED)
  add_library(poise_ga_poses STATIC
    offscreen_renderer.cpp png_file.cpp policy_table_entry.cpp pose_picture.cpp
    poses_command.cpp poses_config.cpp render_command.cpp sim_pose_problem.cpp
    sim_step_problem.cpp steps_command.cpp steps_config.cpp)
  add_library(poise::ga_poses ALIAS poise_ga_poses)
  target_link_libraries(poise_ga_poses
    PUBLIC poise_ga poise::sim poise::policy poise::model poise::est_push_config poise::est_push
    PRIVATE OpenGL::EGL OpenGL::OpenGL PNG::PNG mujoco::mujoco TBB::tbb
            nlohmann_json::nlohmann_json poise::yaml_fields poise::rt_tools poise::warnings)
endif()

add_executable(poise-ga main.cpp)
target_link_libraries(poise-ga PRIVATE poise_ga poise::rt_tools poise::warnings)
if(TARGET poise_sim)
  target_link_libraries(poise-ga PRIVATE poise_ga_poses)
  target_compile_definitions(poise-ga PRIVATE POISE_GA_WITH_POSES=1)
endif()

if(POISE_WITH_BENCH)
  target_sources(poise-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench_ga.cpp)
  target_link_libraries(poise-bench PRIVATE poise_ga)
endif()
