# End-to-end tests of the poised program: runs, reports, recording and replay, bad input.
if(TARGET poised)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  # Only the first runs without the simulated robot; the others drive poised with it, which
  # the robot's own build (POISE_WITH_SIM OFF, only the hw and replay drivers) does not have.
  set(names lost_device_ends_the_run_with_exit_1)
  if(POISE_WITH_SIM)
    list(APPEND names sim_stands_and_reports replay_reproduces_recording bad_input_exits_2
                      push_is_reported report_has_timing_fields killed_recording_replays
                      full_disk_is_counted faults_are_detected_and_survived
                    telemetry_thread_runs_at_its_priority)
  endif()
  foreach(name IN LISTS names)
    add_test(NAME poised.${name}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_poised.py ${name}
              $<TARGET_FILE:poised> ${PROJECT_SOURCE_DIR}/config/tigerbot.yaml)
    set_tests_properties(poised.${name} PROPERTIES TIMEOUT 300)
  endforeach()
  # scripts/soak.sh's rank test of overruns near a monitor's kill: exact, calibrated, able to fail.
  add_test(NAME soak.rank_test_is_calibrated
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_soak_rank.py
            ${PROJECT_SOURCE_DIR}/scripts/soak.sh)
  set_tests_properties(soak.rank_test_is_calibrated PROPERTIES TIMEOUT 120)
  add_test(NAME soak.trace_bad_arguments_exit_2
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_soak_trace_cli.py
            ${PROJECT_SOURCE_DIR}/scripts/soak_trace.py)
  set_tests_properties(soak.trace_bad_arguments_exit_2 PROPERTIES TIMEOUT 60)
  # The hardware link made visible: poised --driver hw against poise-emu with a tenth of the
  # board's frames garbled; every counter in the report, link health on stderr.
  if(TARGET poise-emu AND TARGET poise_hw_robot)
    add_test(NAME poised.hw_link_counters_against_emu
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/emu/poised_on_emu.py
              --build ${CMAKE_BINARY_DIR} --seconds 3 --garble 0.1 --no-telemetry --check)
    set_tests_properties(poised.hw_link_counters_against_emu PROPERTIES TIMEOUT 120)
  endif()
endif()

# The report's push log, fed on the RT thread.
if(TARGET poise_push_event_log)
  add_executable(test_push_event_log test_push_event_log.cpp)
  target_link_libraries(test_push_event_log PRIVATE poise_push_event_log poise::alloc_counter
                        GTest::gtest_main poise::warnings)
  gtest_discover_tests(test_push_event_log)
endif()
