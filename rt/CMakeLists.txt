# The loop machinery: rings, mailbox, histograms, clocks, the fixed-rate loop, RT start-up.
add_library(poise_rt STATIC rt_setup.cpp)
add_library(poise::rt ALIAS poise_rt)
target_sources(poise_rt PRIVATE
  fixed_rate_loop.hpp latency_histogram.hpp loop_clock.hpp mailbox.hpp rt_setup.hpp
  spsc_ring.hpp)
target_link_libraries(poise_rt PUBLIC poise::config_error Threads::Threads PRIVATE poise::warnings)

# Start-up, reporting and supervision helpers shared by the programs (never on the RT path).
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_library(poise_rt_tools STATIC cli_args.cpp timing_report.cpp watchdog.cpp)
add_library(poise::rt_tools ALIAS poise_rt_tools)
target_link_libraries(poise_rt_tools PUBLIC poise::rt nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::SYSTEMD poise::warnings)

# Counting operator new: an OBJECT library so the replacement is linked into the executable
# itself (a static archive member that nothing references would be dropped).
add_library(poise_alloc_counter OBJECT alloc_counter.cpp)
add_library(poise::alloc_counter ALIAS poise_alloc_counter)
target_link_libraries(poise_alloc_counter PRIVATE poise::warnings)

# The error every loader throws on bad input (file, field, reason): shared vocabulary.
add_library(poise_config_error INTERFACE)
add_library(poise::config_error ALIAS poise_config_error)
target_sources(poise_config_error PRIVATE config_error.hpp)

# Reading configuration YAML: typed, range-checked fields with the file and the dotted field
# path in every ConfigError. Every loader reads through it (start-up only).
add_library(poise_yaml_fields STATIC yaml_fields.cpp)
add_library(poise::yaml_fields ALIAS poise_yaml_fields)
target_link_libraries(poise_yaml_fields PUBLIC poise::config_error yaml-cpp PRIVATE poise::warnings)
