# poised, the controller process. Added from the top level after every part, because it links
# them all; parts a build leaves out (the simulator, the hardware drivers) are left out here.
# poised's configuration and the pipeline's setup from it, shared with poise-campaign's fault
# trials (which run the same pipeline), poise-export and poise-plot.
add_library(poise_poised_setup STATIC poised_config.cpp pipeline_setup.cpp)
target_link_libraries(poise_poised_setup PUBLIC poise::pipeline poise::faults poise_model
  poise_est_push_config poise_policy poise::yaml_fields PRIVATE poise::warnings)
if(TARGET poise_hw_robot)
  target_link_libraries(poise_poised_setup PRIVATE poise_hw_robot)
  target_compile_definitions(poise_poised_setup PRIVATE POISE_HAVE_HW)
endif()

# The report's log of detected pushes, fed on the RT thread (a library of its own for its test).
add_library(poise_push_event_log STATIC push_event_log.cpp)
target_link_libraries(poise_push_event_log PUBLIC poise::estimate PRIVATE poise::warnings)

# A cycle as telemetry sees it (records and events), shared with poise-export and poise-plot.
add_library(poise_telemetry_fill STATIC telemetry_fill.cpp)
target_link_libraries(poise_telemetry_fill PUBLIC poise::rt poise::pipeline poise_telemetry_types
  PRIVATE poise::warnings)

add_executable(poised poised_main.cpp poised_report.cpp link_report.cpp)
target_link_libraries(poised PRIVATE poise_poised_setup poise_telemetry_fill poise::pipeline
  poise::rt_tools poise::replay poise::faults poise::alloc_counter poise::yaml_fields
  poise_push_event_log
  poise::warnings)
target_link_libraries(poised PRIVATE poise_model poise_est_push poise_policy poise_telemetry)
if(TARGET poise_sim)
  target_link_libraries(poised PRIVATE poise_sim)
  target_compile_definitions(poised PRIVATE POISE_HAVE_SIM)
endif()
if(TARGET poise_hw_robot)
  target_link_libraries(poised PRIVATE poise_hw_robot)
  target_compile_definitions(poised PRIVATE POISE_HAVE_HW)
endif()
