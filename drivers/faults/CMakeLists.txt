# Faults injected at the driver boundary (poised --fault, poise-campaign --faults): the spec
# parser and FaultyRobot, a RobotIo around the simulated robot.
add_library(poise_faults STATIC fault_spec.cpp faulty_robot.cpp)
add_library(poise::faults ALIAS poise_faults)
target_link_libraries(poise_faults PUBLIC poise::driver_io poise::rt PRIVATE poise::warnings)
