# The one SVG figure writer (campaign trial plots, poise-plot).
add_library(poise_svg STATIC svg_figure.cpp)
target_link_libraries(poise_svg PUBLIC poise::rt PRIVATE poise::warnings)
