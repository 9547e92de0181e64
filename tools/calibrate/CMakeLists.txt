# poise-calibrate: measures a robot's calibration (docs/robot-setup.md) on the real robot or the
# simulator. The fits and the procedure are a library of their own, for the tests.
add_library(poise_calibrate STATIC calibration_fit.cpp calibration_procedure.cpp)
find_package(nlohmann_json REQUIRED)
target_link_libraries(poise_calibrate PUBLIC poise::model poise::driver_io Eigen3::Eigen
  PRIVATE poise::est_current nlohmann_json::nlohmann_json poise::warnings)

add_executable(poise-calibrate main.cpp)
target_link_libraries(poise-calibrate PRIVATE poise_calibrate poise_poised_setup poise::rt_tools
  poise::warnings)
if(TARGET poise_sim)
  target_link_libraries(poise-calibrate PRIVATE poise_sim)
  target_compile_definitions(poise-calibrate PRIVATE POISE_HAVE_SIM)
endif()
if(TARGET poise_hw_robot)
  target_link_libraries(poise-calibrate PRIVATE poise_hw_robot)
  target_compile_definitions(poise-calibrate PRIVATE POISE_HAVE_HW)
endif()
