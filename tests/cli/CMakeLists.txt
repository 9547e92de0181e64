# Every program's command line, read by rt/cli_args: --help prints the usage and exits 0; an
# unknown flag exits 2 with a message naming it. One pair of tests a program (a subcommand
# each for poise-ga).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(poise_cli_programs poised poise-bench poise-calibrate poise-campaign poise-emu poise-export poise-model poise-monitor
    poise-plot poise-train poise-own-motion
    poise-stance poise-telemetry-demo poise-timing)
foreach(prog IN LISTS poise_cli_programs)
  if(TARGET ${prog})
    add_test(NAME cli.${prog}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py
              $<TARGET_FILE:${prog}> ${prog})
  endif()
endforeach()
if(TARGET poise-ga)
  set(subcommands bench plot)
  if(TARGET poise_ga_poses)
    list(APPEND subcommands poses render)
  endif()
  foreach(sub IN LISTS subcommands)
    add_test(NAME cli.poise-ga.${sub}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py
              $<TARGET_FILE:poise-ga> "poise-ga ${sub}" ${sub})
  endforeach()
endif()
