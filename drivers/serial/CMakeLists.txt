# termios serial ports and the IO thread that serves one (used by every serial driver).
add_library(poise_serial STATIC serial_port.cpp serial_link.cpp)
add_library(poise::serial ALIAS poise_serial)
target_link_libraries(poise_serial PUBLIC poise::rt PRIVATE poise::warnings)
