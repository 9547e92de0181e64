# Telemetry over Cyclone DDS: the IDL types, the publisher the controller links
# (poise_telemetry) and the subscriber library for tools (poise_telemetry_sub).
find_package(CycloneDDS REQUIRED)

# idlc_generate makes an INTERFACE library whose sources every consumer would compile again;
# compile them once, here, into a static library.
idlc_generate(TARGET poise_telemetry_idl
  FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/poise_telemetry.idl
        ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_msgs.idl
  DEFAULT_EXTENSIBILITY final)

add_library(poise_telemetry_types STATIC
  dds_participant.cpp
  telemetry_config.cpp
  telemetry_event.cpp
  telemetry_samples.cpp
  telemetry_topics.cpp)
target_link_libraries(poise_telemetry_types
  PRIVATE poise_telemetry_idl poise::warnings
  PUBLIC CycloneDDS::ddsc poise::rt poise::driver_io poise::estimate poise::policy_output
         poise::yaml_fields)
# The generated IDL headers are declared here, with the types, as this is the library that
# passes their folder on (linking poise_telemetry_idl itself would compile its sources again).
target_sources(poise_telemetry_types
  PRIVATE dds_error.hpp received_status.hpp telemetry_names.hpp telemetry_record.hpp
          telemetry_status.hpp
  PUBLIC FILE_SET idl_headers TYPE HEADERS BASE_DIRS ${CMAKE_CURRENT_BINARY_DIR}
    FILES ${CMAKE_CURRENT_BINARY_DIR}/poise_telemetry.h ${CMAKE_CURRENT_BINARY_DIR}/ros2_msgs.h)
add_dependencies(poise_telemetry_types poise_telemetry_idl_generate)
set_source_files_properties(telemetry_config.cpp PROPERTIES
  COMPILE_DEFINITIONS POISE_SHIPPED_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

add_library(poise_telemetry STATIC telemetry_publisher.cpp)
add_library(poise::telemetry ALIAS poise_telemetry)
target_link_libraries(poise_telemetry PUBLIC poise_telemetry_types Threads::Threads
  PRIVATE poise::warnings)

add_library(poise_telemetry_sub STATIC telemetry_subscriber.cpp)
add_library(poise::telemetry_sub ALIAS poise_telemetry_sub)
target_link_libraries(poise_telemetry_sub PUBLIC poise_telemetry_types PRIVATE poise::warnings)

if(POISE_WITH_BENCH)
  target_sources(poise-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/bench_telemetry.cpp)
  target_link_libraries(poise-bench PRIVATE poise_telemetry)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/bench_telemetry.cpp
    TARGET_DIRECTORY poise-bench PROPERTIES
    COMPILE_DEFINITIONS POISE_DDS_LOOPBACK_XML="${PROJECT_SOURCE_DIR}/config/dds/loopback.xml")
endif()
