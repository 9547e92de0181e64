# Telemetry: configuration, conversion, and publisher/subscriber over loopback (in-process
# and with the demo producer in a child process).
set(_ipc_defs
  POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  POISE_DDS_LOOPBACK_XML="${PROJECT_SOURCE_DIR}/config/dds/loopback.xml"
  POISE_DEMO_BIN="$<TARGET_FILE:poise-telemetry-demo>"
  POISE_MONITOR_BIN="$<TARGET_FILE:poise-monitor>")

add_executable(test_ipc
  test_monitor_output.cpp
  test_telemetry_config.cpp
  test_telemetry_cross_process.cpp
  test_telemetry_publisher.cpp
  test_telemetry_samples.cpp)
target_compile_definitions(test_ipc PRIVATE ${_ipc_defs})
target_link_libraries(test_ipc PRIVATE poise::telemetry poise::telemetry_sub poise_monitor_lib
  poise_telemetry_demo_record poise::alloc_counter GTest::gtest_main poise::warnings)
add_dependencies(test_ipc poise-telemetry-demo poise-monitor)
if(POISE_TSAN)
  gtest_discover_tests(test_ipc PROPERTIES TIMEOUT 120 ENVIRONMENT
    "TSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tsan_cyclonedds.supp")
else()
  gtest_discover_tests(test_ipc PROPERTIES TIMEOUT 60)
endif()

# poised itself as the publisher (needs the simulator): the defaults a user starts it with,
# and the ROS 2 joint names.
if(TARGET poised AND POISE_WITH_SIM)
  add_executable(test_ipc_poised test_poised_telemetry.cpp)
  target_compile_definitions(test_ipc_poised PRIVATE ${_ipc_defs}
    POISED_BIN="$<TARGET_FILE:poised>")
  target_link_libraries(test_ipc_poised PRIVATE poise::telemetry_sub GTest::gtest_main
    poise::warnings)
  add_dependencies(test_ipc_poised poised poise-monitor)
  gtest_discover_tests(test_ipc_poised PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)
endif()
