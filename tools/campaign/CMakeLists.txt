# poise-campaign: seeded push campaigns on the simulated robot (docs/estimation.md). Needs the
# simulator (MuJoCo) and the push estimator (which needs the robot model).
if(POISE_WITH_SIM AND TARGET poise::sim AND TARGET poise::est_push)
  find_package(nlohmann_json REQUIRED)
  add_library(poise_campaign STATIC campaign_config.cpp campaign_report.cpp campaign_runner.cpp
              controllers.cpp fault_campaign.cpp impulse_sweep.cpp recording_training.cpp
              svg_plot.cpp training.cpp trial.cpp trial_wire.cpp)
  add_library(poise::campaign ALIAS poise_campaign)
  target_link_libraries(poise_campaign PUBLIC poise::est_push poise::sim poise::policy poise::rt_tools
                        nlohmann_json::nlohmann_json Threads::Threads poise::faults poise_poised_setup poise_mpi
                        poise::push_labels
                        PRIVATE poise::yaml_fields poise_svg
                        poise::warnings)
  add_executable(poise-campaign main.cpp step_figure.cpp)
  # The step figure's frames: the pose optimiser's offscreen renderer and PNG writer.
  find_package(mujoco REQUIRED)
  target_link_libraries(poise-campaign PRIVATE poise_campaign poise_ga_poses poise_svg
                        mujoco::mujoco poise::warnings)
  # poise-own-motion: the own-motion prediction against the sim's true servo effort.
  add_executable(poise-own-motion own_motion_check.cpp)
  target_link_libraries(poise-own-motion PRIVATE poise_campaign poise::warnings)
  # poise-train: the same training from poised recordings and a labels file.
  add_executable(poise-train train_main.cpp)
  target_link_libraries(poise-train PRIVATE poise_campaign poise::warnings)
endif()
