add_executable(poise-timing poise_timing.cpp synthetic_workload.cpp)
target_link_libraries(poise-timing PRIVATE poise::rt poise::rt_tools poise::alloc_counter
  poise::warnings)
