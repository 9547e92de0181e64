# poise-campaign on the simulated robot: a few trials (seconds), the CLI's exit codes.
if(TARGET poise::campaign)
  add_executable(test_tools_campaign test_campaign.cpp)
  target_link_libraries(test_tools_campaign PRIVATE poise::campaign GTest::gtest_main
                        poise::warnings)
  target_compile_definitions(test_tools_campaign PRIVATE POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             POISE_CAMPAIGN_BIN="$<TARGET_FILE:poise-campaign>")
  add_dependencies(test_tools_campaign poise-campaign)
  gtest_discover_tests(test_tools_campaign DISCOVERY_TIMEOUT 30)

  # Under mpirun the trials are spread over the ranks and gathered: the JSON must be the same
  # bytes as one process's. CI runs as root, hence --allow-run-as-root; --oversubscribe lets 2
  # ranks run on 1 core.
  find_program(POISE_MPIRUN NAMES mpirun mpiexec)
  if(POISE_MPIRUN)
    set(out ${CMAKE_CURRENT_BINARY_DIR})
    set(args --config ${PROJECT_SOURCE_DIR}/config/estimators/tigerbot_campaign.yaml --trials 4
        --quiet-trials 0 --controllers hold,poise --threads 1 --no-progress)
    add_test(NAME poise_campaign_cli_mpi_two_ranks_equal_one_process
      COMMAND ${CMAKE_COMMAND}
      "-DRUN_A=$<TARGET_FILE:poise-campaign>;${args};--json;${out}/mpi1.json"
      "-DRUN_B=${POISE_MPIRUN};-np;2;--oversubscribe;--allow-run-as-root;$<TARGET_FILE:poise-campaign>;${args};--json;${out}/mpi2.json"
      -DJSON_A=${out}/mpi1.json -DJSON_B=${out}/mpi2.json
      -P ${CMAKE_CURRENT_SOURCE_DIR}/same_bytes.cmake)
    set_tests_properties(poise_campaign_cli_mpi_two_ranks_equal_one_process PROPERTIES
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
endif()

# poise-train against poise-campaign --train on the same pushes: the campaign's trials run again
# by poised with --record, trained from the recordings and labels, both evaluated on held-out
# trials (about 40 s: 10 training and 10 evaluation trials, 10 poised runs).
if(TARGET poise-train AND TARGET poised)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME campaign.train_from_recordings_matches_campaign_training
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/campaign/train_from_recordings.py
            --build ${CMAKE_BINARY_DIR} --trials 10 --eval-trials 10 --check)
  set_tests_properties(campaign.train_from_recordings_matches_campaign_training PROPERTIES TIMEOUT 600)
endif()
