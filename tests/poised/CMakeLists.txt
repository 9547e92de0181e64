# End-to-end tests of the poised program: runs, reports, recording and replay, bad input.
if(TARGET poised)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  foreach(name IN ITEMS sim_stands_and_reports replay_reproduces_recording bad_input_exits_2
                        push_is_reported report_has_timing_fields killed_recording_replays
                        full_disk_is_counted faults_are_detected_and_survived)
    add_test(NAME poised.${name}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_poised.py ${name}
              $<TARGET_FILE:poised> ${PROJECT_SOURCE_DIR}/config/tigerbot.yaml)
    set_tests_properties(poised.${name} PROPERTIES TIMEOUT 300)
  endforeach()
  # The hardware link made visible: poised --driver hw against poise-emu with a tenth of the
  # board's frames garbled; every counter in the report, link health on stderr.
  if(TARGET poise-emu AND TARGET poise_hw_robot)
    add_test(NAME poised.hw_link_counters_against_emu
      COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/emu/poised_on_emu.py
              --build ${CMAKE_BINARY_DIR} --seconds 3 --garble 0.1 --no-telemetry --check)
    set_tests_properties(poised.hw_link_counters_against_emu PROPERTIES TIMEOUT 120)
  endif()
endif()
