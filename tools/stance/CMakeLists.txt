# poise-stance: standing cheaply (docs/method.md §9), searched in the simulator.
if(POISE_WITH_SIM)
  find_package(nlohmann_json 3 REQUIRED)
  add_library(poise_stance STATIC stance_search.cpp)
  target_link_libraries(poise_stance PUBLIC poise::sim poise::policy
                        PRIVATE poise::est_current poise::yaml_fields poise::warnings)
  add_executable(poise-stance main.cpp)
  target_link_libraries(poise-stance PRIVATE poise_stance poise::rt_tools nlohmann_json::nlohmann_json
                        poise::warnings)
endif()
