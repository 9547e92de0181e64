# The interface every robot driver implements (hardware, simulator, replay).
add_library(poise_driver_io INTERFACE)
add_library(poise::driver_io ALIAS poise_driver_io)
