# The pipeline: the order of one cycle, the safe stance, the output limits and the recorder.
# It composes the parts (a driver, an estimator stage, a policy stage), so it sits above them
# and below poised.
add_library(poise_pipeline STATIC pipeline.cpp output_limiter.cpp safety_supervisor.cpp
  sensor_health.cpp recorder.cpp)
add_library(poise::pipeline ALIAS poise_pipeline)
target_link_libraries(poise_pipeline PUBLIC poise::rt poise::config_error poise::driver_io poise::estimate
  poise::policy_output PRIVATE poise::warnings)
