# poise-plot: a recording drawn as SVG figures (tools/svg), as the thesis drew its trials.
add_executable(poise-plot plot_main.cpp)
target_link_libraries(poise-plot PRIVATE poise_svg poise_recording_robot poise_poised_setup
  poise_telemetry_fill poise::pipeline poise::rt_tools poise::warnings)
