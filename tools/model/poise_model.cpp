// poise-model: loads a robot description (the robot YAML and the URDF it names), checks the
// in-loop model against itself and against MuJoCo, times it, and writes a JSON summary.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <vector>

#include "estimators/model/gravity.hpp"
#include "estimators/model/kinematics.hpp"
#include "estimators/model/leg_ik.hpp"
#include "estimators/model/robot_model.hpp"
#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "tools/model/model_checks.hpp"
#ifdef POISE_MODEL_WITH_MUJOCO
#include "tools/model/mujoco_checks.hpp"
#endif

namespace {

constexpr const char* kHelp = R"(usage: poise-model --config FILE --json OUT [options]
  --config FILE    the robot YAML (names its URDF), e.g. config/robots/tigerbot/tigerbot.yaml
  --json OUT       write the summary here ('-' for stdout)
  --ik-poses N     random poses for the IK(FK(q)) = q check, both legs each (default 100000)
  --mujoco-poses N random poses for the MuJoCo cross-checks (default 1000)
  --seed N         random seed (default 1)
Exit codes: 0 ok, 1 runtime failure, 2 bad command line or bad robot description.
)";

// Median over batches of the mean time per call, in ns.
template <typename F>
double median_ns_per_call(F&& f) {
  constexpr int kBatches = 101, kCalls = 2000;
  std::vector<double> ns(kBatches);
  for (int i = 0; i < 200; ++i) f();  // warm caches
  for (int b = 0; b < kBatches; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < kCalls; ++i) f();
    const auto t1 = std::chrono::steady_clock::now();
    ns[static_cast<size_t>(b)] = std::chrono::duration<double, std::nano>(t1 - t0).count() / kCalls;
  }
  std::nth_element(ns.begin(), ns.begin() + kBatches / 2, ns.end());
  return ns[kBatches / 2];
}

int run(int argc, char** argv) {
  using namespace poise;
  using namespace poise::model;
  CliArgs args(argc, argv,
               {.valued = {"--config", "--json", "--ik-poses", "--mujoco-poses", "--seed"}});
  if (args.help()) {
    std::fputs(kHelp, stdout);
    return kExitOk;
  }
  const std::string config = args.required("--config");
  const std::string json_path = args.required("--json");
  const long ik_poses = static_cast<long>(args.integer("--ik-poses", 100000, 1, 100000000));
  [[maybe_unused]] const int mj_poses =
      static_cast<int>(args.integer("--mujoco-poses", 1000, 1, 10000000));
  const auto seed = static_cast<uint64_t>(args.integer("--seed", 1, 0, INT64_MAX));

  const RobotModel model = load_robot_model(config);

  nlohmann::json out;
  out["robot"] = model.robot_name;
  out["config"] = config;
  out["urdf"] = model.urdf_path;
  out["mass_kg"] = model.mass_kg;
  out["height_m"] = model.height_m;
  nlohmann::json joints = nlohmann::json::array();
  for (const Joint& j : model.joints) {
    joints.push_back({{"name", j.name},
                      {"short", j.short_name},
                      {"lower_rad", j.lower_rad},
                      {"upper_rad", j.upper_rad},
                      {"urdf_lower_rad", j.urdf_lower_rad},
                      {"urdf_upper_rad", j.urdf_upper_rad},
                      {"effort_Nm", j.effort_Nm},
                      {"velocity_rad_s", j.velocity_rad_s},
                      {"servo_channel", j.servo_channel}});
  }
  out["joints"] = joints;
  for (int s : {kLeft, kRight}) {
    const Leg& L = model.legs[static_cast<size_t>(s)];
    nlohmann::json dh = nlohmann::json::array();
    for (size_t k = 0; k < kLegJoints; ++k) {
      const DhRow& r = L.dh.rows[k];
      dh.push_back({{"joint", model.joints[static_cast<size_t>(L.q[k])].name},
                    {"theta_offset_rad", r.theta_offset_rad},
                    {"d_m", r.d_m},
                    {"a_m", r.a_m},
                    {"alpha_rad", r.alpha_rad}});
    }
    out[s == kLeft ? "dh_left" : "dh_right"] = dh;
  }

  // Standing: COM, the split and the gravity torques (level base, COM-based split).
  RobotData data = make_robot_data(model);
  std::vector<double> tau(static_cast<size_t>(model.nq()));
  const std::vector<double>& standing = model.standing();
  gravity_torque(model, data, standing, Eigen::Matrix3d::Identity(), Support::kDoubleByCom, tau);
  nlohmann::json st;
  st["com_P_m"] = {data.p_P_com.x(), data.p_P_com.y(), data.p_P_com.z()};
  st["com_height_above_soles_m"] =
      data.p_P_com.z() - 0.5 * (data.p_P_sole[0].z() + data.p_P_sole[1].z());
  st["load_share_left_right"] = {data.load_share[0], data.load_share[1]};
  nlohmann::json tj;
  for (size_t j = 0; j < tau.size(); ++j) tj[model.joints[j].short_name] = tau[j];
  st["gravity_tau_Nm"] = tj;
  out["standing"] = st;

  const IkRoundtrip ik = ik_roundtrip(model, ik_poses, seed);
  out["ik_roundtrip_max_err_rad"] = ik.max_err_rad;
  out["ik_roundtrip_max_pos_err_m"] = ik.max_pos_err_m;
  out["ik_roundtrip_calls"] = ik.calls;
  out["ik_roundtrip_failures"] = ik.failures;

#ifdef POISE_MODEL_WITH_MUJOCO
  const FkVsMujoco fk = fk_vs_mujoco(model, mj_poses, seed);
  const GravityVsMujoco gv = gravity_vs_mujoco(model, mj_poses, seed);
  out["fk_vs_mujoco_max_err_m"] = fk.max_pos_err_m;
  out["fk_vs_mujoco_max_rot_err"] = fk.max_rot_err;
  out["gravity_vs_mujoco_max_err_Nm"] = gv.max_err_Nm;
  out["gravity_vs_mujoco_single_support_max_err_Nm"] = gv.max_err_single_Nm;
  out["gravity_vs_mujoco_double_support_max_err_Nm"] = gv.max_err_double_Nm;
  out["gravity_vs_mujoco_max_abs_tau_Nm"] = gv.max_abs_tau_Nm;
  out["mujoco_poses"] = mj_poses;
#else
  out["fk_vs_mujoco_max_err_m"] = nullptr;  // built without MuJoCo (POISE_WITH_SIM=OFF)
  out["gravity_vs_mujoco_max_err_Nm"] = nullptr;
#endif

  // Timing on the standing pose nudged every call (so nothing is hoisted out of the loop).
  std::vector<double> q = standing;
  LegAngles ql = leg_angles(model, kLeft, q), qr = leg_angles(model, kRight, q);
  const Pose XL = leg_forward(model, kLeft, ql), XR = leg_forward(model, kRight, qr);
  volatile double sink = 0;
  nlohmann::json ns;
  ns["fk"] = median_ns_per_call([&] {
    q[3] += 1e-12;
    forward_kinematics(model, data, q);
    sink = sink + data.X_PL.back().p.z();
  });
  ns["fk_leg"] = median_ns_per_call([&] {
    ql[3] += 1e-12;
    sink = sink + leg_forward(model, kLeft, ql).p.z();
  });
  ns["ik"] = median_ns_per_call([&] {  // both legs
    LegAngles a{}, b{};
    const IkStatus s1 = leg_inverse(model, kLeft, XL, a);
    const IkStatus s2 = leg_inverse(model, kRight, XR, b);
    sink = sink + a[3] + b[3] + static_cast<double>(s1) + static_cast<double>(s2);
  });
  ns["gravity"] = median_ns_per_call([&] {
    q[3] += 1e-12;
    gravity_torque(model, data, q, Eigen::Matrix3d::Identity(), Support::kDoubleByCom, tau);
    sink = sink + tau[3];
  });
  out["median_ns_per_call"] = ns;

  const std::string text = out.dump(2) + "\n";
  if (json_path == "-") {
    std::fputs(text.c_str(), stdout);
  } else {
    std::ofstream f(json_path);
    if (!f) throw ConfigError(json_path, "--json", "cannot open for writing");
    f << text;
    if (!f) {
      std::fprintf(stderr, "poise-model: writing %s failed\n", json_path.c_str());
      return kExitRuntime;
    }
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  return poise::run_program("poise-model", run, argc, argv);
}
