// poise-stance: standing cheaply (docs/method.md §9). Searches the simulator for the stable stance
// that draws the least total sensed current and reports the saving against the default stance.
//   poise-stance --config config/policy/stance.yaml --json OUT [--quick]
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "rt/cli_args.hpp"
#include "rt/config_error.hpp"
#include "tools/stance/stance_search.hpp"

namespace {

nlohmann::json to_json(const poise::stance::StanceEval& e) {
  nlohmann::json j;
  for (int k = 0; k < poise::stance::kParams; ++k)
    j["params"][poise::stance::param_name(k)] = e.p[k];
  j["q_rad"] = e.q_rad;
  j["within_limits"] = e.within_limits;
  j["stable"] = e.stable;
  j["pushes_checked"] = e.pushes_checked;
  j["pushes_ok"] = e.pushes_ok;
  j["sensed_A"] = e.sensed_A;
  j["total_A"] = e.total_A;
  j["drift_deg"] = e.max_tilt_deg;
  j["max_rate_radps"] = e.max_rate_radps;
  return j;
}

constexpr const char* kUsage =
    "usage: poise-stance --config FILE --json OUT [--quick]\n"
    "  Searches the simulated robot for the stable stance drawing the least current and\n"
    "  reports the saving against the default stance (docs/policy.md, \"Standing cheaply\").\n"
    "  Exit 0: a stable stance found; 1: none; 2: bad input.\n";

int run(int argc, char** argv) {
  const poise::CliArgs args(argc, argv,
                            {.valued = {"--config", "--json"}, .switches = {"--quick"}});
  if (args.help()) {
    std::cout << kUsage;
    return poise::kExitOk;
  }
  const std::string config = args.required("--config");
  const std::string json_out = args.required("--json");
  const bool quick = args.has("--quick");
  poise::stance::StanceSearchConfig cfg = poise::stance::load_stance_search_config(config);
  if (quick) cfg.grid = {3, 2, 2, 1}, cfg.refine_rounds = 1, cfg.finalists = 2;
  poise::stance::StanceSearch search(cfg);
  poise::stance::StanceEval best, standard;
  const auto all = search.run(best, standard);
  const double saving_sensed =
      standard.sensed_A > 0 ? 1.0 - best.sensed_A / standard.sensed_A : 0.0;
  const double saving_total = standard.total_A > 0 ? 1.0 - best.total_A / standard.total_A : 0.0;
  nlohmann::json j;
  j["config"] = config;
  j["evaluations"] = search.evaluations();
  j["default"] = to_json(standard);
  j["best"] = to_json(best);
  j["saving_sensed_pct"] = 100.0 * saving_sensed;
  j["saving_total_pct"] = 100.0 * saving_total;
  j["goal_pct"] = 30.0;
  j["goal_met"] = best.pushes_ok && saving_sensed >= 0.30;
  for (const auto& e : all) j["candidates"].push_back(to_json(e));
  std::ofstream(json_out) << j.dump(2) << "\n";
  std::printf("default stance: %.3f A sensed (%.3f A all servos)\n", standard.sensed_A,
              standard.total_A);
  std::printf(
      "cheapest stable stance: %.3f A sensed (%.3f A all servos), knee %.3f ankle %+.3f hip "
      "%+.3f width %.3f rad%s\n",
      best.sensed_A, best.total_A, best.p[0], best.p[1], best.p[2], best.p[3],
      best.pushes_ok ? "" : " (FAILED the check pushes)");
  std::printf("saving: %.1f %% sensed, %.1f %% all servos (goal 30 %%), %d evaluations\n",
              100.0 * saving_sensed, 100.0 * saving_total, search.evaluations());
  return best.stable ? poise::kExitOk : poise::kExitRuntime;
}

}  // namespace

int main(int argc, char** argv) {
  return poise::run_program("poise-stance", run, argc, argv);
}
