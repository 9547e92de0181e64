# poise-campaign on the simulated robot: a few trials (seconds), the CLI's exit codes.
if(TARGET poise::campaign)
  add_executable(test_tools_campaign test_campaign.cpp)
  target_link_libraries(test_tools_campaign PRIVATE poise::campaign GTest::gtest_main
                        poise::warnings)
  target_compile_definitions(test_tools_campaign PRIVATE POISE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             POISE_CAMPAIGN_BIN="$<TARGET_FILE:poise-campaign>")
  add_dependencies(test_tools_campaign poise-campaign)
  gtest_discover_tests(test_tools_campaign DISCOVERY_TIMEOUT 30)
endif()
