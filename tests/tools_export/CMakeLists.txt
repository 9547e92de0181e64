# poise-export and poise-plot end to end; the MCAP is read by @mcap/core and Foxglove's CDR
# decoder (npm, installed by scripts/setup.sh), never by poise's own code.
if(TARGET poised AND TARGET poise-export AND TARGET poise-plot AND POISE_WITH_SIM)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  foreach(name IN ITEMS mcap_is_read_by_an_independent_reader plot_draws_the_run_and_each_push
                        bad_input_exits_2)
    add_test(NAME export.${name}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_export.py ${name}
              $<TARGET_FILE:poised> $<TARGET_FILE:poise-export> $<TARGET_FILE:poise-plot>
              ${PROJECT_SOURCE_DIR}/config/tigerbot.yaml
              ${PROJECT_SOURCE_DIR}/config/robots/tigerbot/tigerbot.urdf)
    set_tests_properties(export.${name} PROPERTIES TIMEOUT 300)
  endforeach()
endif()
