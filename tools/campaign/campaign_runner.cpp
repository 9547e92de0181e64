#include "tools/campaign/campaign_runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <random>
#include <thread>

#include "tools/campaign/trial_wire.hpp"

namespace poise::campaign {

std::vector<TrialSpec> make_trial_specs(const CampaignConfig& cfg) {
  std::vector<TrialSpec> base;
  const auto R = static_cast<int>(cfg.regions.size());
  const auto C = static_cast<int>(cfg.classes.size());
  for (int i = 0; i < cfg.trials + cfg.quiet_trials; ++i) {
    TrialSpec s;
    s.index = i;
    s.seed = cfg.seed * 100'000 + static_cast<uint64_t>(i) + 1;
    std::mt19937_64 rng(s.seed * 0x9E3779B97F4A7C15ull);
    auto uniform = [&](double lo, double hi) {
      return std::uniform_real_distribution<double>(lo, hi)(rng);
    };
    if (i >= cfg.trials) {
      s.quiet = true;
      s.length_s = cfg.quiet_trial_s;
      base.push_back(s);
      continue;
    }
    s.region = cfg.regions[static_cast<std::size_t>(i % R)];
    s.magnitude_class = cfg.classes[static_cast<std::size_t>((i / R) % C)];
    const bool coronal = s.region == 9 || s.region == 10;
    const auto& range =
        coronal ? cfg.coronal_Nm[s.magnitude_class - 1] : cfg.sagittal_Nm[s.magnitude_class - 1];
    s.magnitude_Nm = uniform(range[0], range[1]);
    const bool flip = uniform(0, 1) < 0.5;
    const double centre = coronal ? (flip ? 270.0 : 90.0) : (flip ? 180.0 : 0.0);
    s.from_deg = centre + uniform(-cfg.direction_jitter_deg, cfg.direction_jitter_deg);
    s.duration_s = uniform(cfg.duration_min_s, cfg.duration_max_s);
    s.t_push_s = uniform(cfg.push_t_min_s, cfg.push_t_max_s);
    s.length_s = s.t_push_s + cfg.after_push_s;
    // Drawn last, so that the other draws are those of a campaign without areas.
    if (!cfg.fixed_points) {
      const auto& area = cfg.area_m[static_cast<std::size_t>(s.region - 1)];
      for (std::size_t ax = 0; ax < 3; ++ax)
        s.offset_m[ax] =
            area[ax][1] > area[ax][0] ? uniform(area[ax][0], area[ax][1]) : area[ax][0];
    }
    base.push_back(s);
  }
  std::vector<TrialSpec> specs;
  for (const std::string& ctl : cfg.controllers)
    for (TrialSpec s : base) {
      s.controller = ctl;
      specs.push_back(s);
    }
  // One recorded trial per region (the first controller's first trial of it), for the plots.
  if (cfg.all_series)
    for (TrialSpec& s : specs) s.record = true;
  if (!cfg.plots_dir.empty()) {
    std::vector<bool> seen(11, false);
    for (TrialSpec& s : specs)
      if (!s.quiet && s.controller == cfg.controllers.front() && !seen[s.region]) {
        seen[s.region] = true;
        s.record = true;
      }
  }
  return specs;
}

std::vector<TrialResult> run_trials(const TrialContext& ctx, const std::vector<TrialSpec>& specs,
                                    int threads, bool progress) {
  // Under mpirun each rank takes every size-th spec (round-robin, so that each rank gets its
  // share of every controller and region), then every rank gets every result.
  const bool spread = ctx.mpi != nullptr && ctx.mpi->active() && ctx.mpi->size() > 1;
  std::vector<std::size_t> mine;
  for (std::size_t i = 0; i < specs.size(); ++i)
    if (!spread || static_cast<int>(i % static_cast<std::size_t>(ctx.mpi->size())) == ctx.mpi->rank())
      mine.push_back(i);
  progress = progress && (!spread || ctx.mpi->rank() == 0);
  std::vector<TrialResult> results(specs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const int n_threads =
      std::max(1, threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency()));
  auto worker = [&] {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= mine.size()) return;
      try {
        results[mine[k]] = run_trial(ctx, specs[mine[k]]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = mine.size();
      }
      done.fetch_add(1);
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int k = 0; k < n_threads; ++k) pool.emplace_back(worker);
  auto draw = [&](std::size_t n) {
    if (!progress) return;
    constexpr int kWidth = 40;
    const double frac =
        mine.empty() ? 1.0 : static_cast<double>(n) / static_cast<double>(mine.size());
    const int fill = static_cast<int>(frac * kWidth);
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu trials, %d threads%s, %.1f s", fill,
                 "########################################", kWidth - fill, "", n, mine.size(),
                 n_threads, spread ? " (rank 0's share)" : "", el);
    std::fflush(stderr);
  };
  while (done.load() < mine.size() && !error) {
    draw(done.load());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const std::lock_guard<std::mutex> lock(error_mutex);
    if (error) break;
  }
  for (std::thread& t : pool) t.join();
  draw(done.load());
  if (progress) std::fprintf(stderr, "\n");
  if (error) std::rethrow_exception(error);
  if (spread) {
    // A rank whose trial threw has rethrown above and never reaches this collective; mpirun
    // then ends the job when that rank exits non-zero.
    std::vector<std::pair<std::size_t, TrialResult>> share;
    for (std::size_t i : mine) share.emplace_back(i, std::move(results[i]));
    for (const std::string& part : ctx.mpi->all_gather(encode_results(share)))
      for (auto& [i, r] : decode_results(part)) results.at(i) = std::move(r);
  }
  return results;
}

}  // namespace poise::campaign
