# The labels file of pushes on the robot: its one reader and writer, for poise-train (which
# reads it) and poise-monitor (which writes the labels a person types live).
add_library(poise_push_labels STATIC push_labels.cpp)
add_library(poise::push_labels ALIAS poise_push_labels)
target_link_libraries(poise_push_labels PUBLIC poise::config_error PRIVATE poise::yaml_fields
                      poise::warnings)
