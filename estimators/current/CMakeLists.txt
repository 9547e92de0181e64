# Current sensing in the estimator: counts → amps (with the RC lag undone) → torque, per-channel
# calibration, saturation, the standing baseline (docs/estimation.md).
add_library(poise_est_current STATIC current_converter.cpp standing_baseline.cpp)
add_library(poise::est_current ALIAS poise_est_current)
target_link_libraries(poise_est_current PUBLIC poise::driver_io PRIVATE poise::warnings)
