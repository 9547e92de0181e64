# The GA is an offline tool: not in the robot's own build (POISE_WITH_SIM OFF).
if(NOT POISE_WITH_SIM)
  return()
endif()
add_executable(tools_ga_tests
  test_fitness_plot.cpp
  test_ga_operators.cpp
  test_pagmo_optimiser.cpp
  test_pose_score.cpp
  test_test_function.cpp
  test_thesis_ga.cpp)
target_link_libraries(tools_ga_tests PRIVATE poise_ga GTest::gtest_main poise::warnings)
gtest_discover_tests(tools_ga_tests)

set(bench_args bench --function quartic --dim 10 --evals 2000 --algo thesis --seed 4 --repeat 2)
set(out ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME poise_ga_cli_bad_flags_exit_2
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:poise-ga>
  "-DCASES=|frobnicate|bench --dim 3|bench --function f4 --dim 3 --evals 100 --algo thesis|bench --function f1 --dim 3 --evals 100 --algo nope|bench --function f1 --dim x3 --evals 100 --algo thesis|bench --function f1 --dim 3 --evals 10 --algo thesis|bench --function f1 --dim 3 --evals 100 --algo thesis --mutation 2|bench --function f1 --dim 3 --evals 100 --algo thesis --bogus 1|bench --function f1 --dim 3 --evals 100 --algo thesis --seed"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit_2.cmake)

# `poise-ga bench --help` prints the usage and exits 0 (it used to read --help as a flag whose
# value was missing and exit 2).
add_test(NAME poise_ga_cli_subcommand_help_prints_usage COMMAND poise-ga bench --help)
set_tests_properties(poise_ga_cli_subcommand_help_prints_usage PROPERTIES
                     PASS_REGULAR_EXPRESSION "usage: poise-ga bench"
                     FAIL_REGULAR_EXPRESSION "poise-ga: ")

add_test(NAME poise_ga_cli_threads_equal_one_thread
  COMMAND ${CMAKE_COMMAND}
  "-DRUN_A=$<TARGET_FILE:poise-ga>;${bench_args};--threads;1;--json;${out}/threads1.json"
  "-DRUN_B=$<TARGET_FILE:poise-ga>;${bench_args};--threads;2;--json;${out}/threads2.json"
  -DJSON_A=${out}/threads1.json -DJSON_B=${out}/threads2.json
  -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_runs.cmake)

# CI runs as root, hence --allow-run-as-root; --oversubscribe lets 2 ranks run on 1 core.
find_program(POISE_MPIRUN NAMES mpirun mpiexec)
if(POISE_MPIRUN)
  add_test(NAME poise_ga_cli_mpi_two_ranks_equal_one_process
    COMMAND ${CMAKE_COMMAND}
    "-DRUN_A=$<TARGET_FILE:poise-ga>;${bench_args};--json;${out}/mpi1.json"
    "-DRUN_B=${POISE_MPIRUN};-np;2;--oversubscribe;--allow-run-as-root;$<TARGET_FILE:poise-ga>;${bench_args};--json;${out}/mpi2.json"
    -DJSON_A=${out}/mpi1.json -DJSON_B=${out}/mpi2.json
    -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_runs.cmake)
endif()

# poses: only where the simulated robot is built.
if(TARGET poise_ga_poses)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(tools_ga_poses_tests
    test_pose_picture.cpp test_poses_table.cpp test_sim_pose_problem.cpp test_sim_step_problem.cpp)
  target_link_libraries(tools_ga_poses_tests PRIVATE poise_ga_poses GTest::gtest_main
                        nlohmann_json::nlohmann_json yaml-cpp poise::warnings)
  target_compile_definitions(tools_ga_poses_tests PRIVATE POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(tools_ga_poses_tests DISCOVERY_TIMEOUT 60)

  add_test(NAME poise_ga_poses_resume_skips_done_cells
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:poise-ga>
    -DCONFIG=${PROJECT_SOURCE_DIR}/tools/ga/poses.yaml -DOUT=${out}/poses_resume.yaml
    -P ${CMAKE_CURRENT_SOURCE_DIR}/poses_resume.cmake)
endif()
