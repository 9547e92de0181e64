# poise-calibrate: its fits, the calibration file's reader, and the procedure on a simulated
# robot built differently from its description (tens of seconds: two lockstep runs).
if(TARGET poise-calibrate AND TARGET poise_sim)
  add_executable(test_tools_calibrate test_calibrate.cpp)
  find_package(nlohmann_json REQUIRED)
  target_link_libraries(test_tools_calibrate PRIVATE poise_calibrate poise::model
                        nlohmann_json::nlohmann_json GTest::gtest_main poise::warnings)
  target_compile_definitions(test_tools_calibrate PRIVATE POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             POISE_CALIBRATE_BIN="$<TARGET_FILE:poise-calibrate>")
  add_dependencies(test_tools_calibrate poise-calibrate)
  gtest_discover_tests(test_tools_calibrate DISCOVERY_TIMEOUT 30)
endif()
