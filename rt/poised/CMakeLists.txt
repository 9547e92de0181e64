# poised, the controller process. Added from the top level after every part, because it links
# them all; parts a build leaves out (the simulator, the hardware drivers) are left out here.
add_executable(poised poised_main.cpp poised_config.cpp poised_report.cpp telemetry_fill.cpp)
target_link_libraries(poised PRIVATE poise::pipeline poise::rt_tools poise::replay
  poise::alloc_counter poise::yaml_fields poise::warnings)
target_link_libraries(poised PRIVATE poise_model poise_est_push poise_policy poise_telemetry)
if(TARGET poise_sim)
  target_link_libraries(poised PRIVATE poise_sim)
  target_compile_definitions(poised PRIVATE POISE_HAVE_SIM)
endif()
if(TARGET poise_hw_robot)
  target_link_libraries(poised PRIVATE poise_hw_robot)
  target_compile_definitions(poised PRIVATE POISE_HAVE_HW)
endif()
