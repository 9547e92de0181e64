poise_add_subdirs()
include(${CMAKE_CURRENT_SOURCE_DIR}/layers.cmake)
