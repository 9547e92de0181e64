#include "policy/balance/step_table.hpp"

#include <algorithm>
#include <sstream>

#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

namespace poise::policy {

namespace {
constexpr const char* kDirNames[2] = {"front", "behind"};
constexpr const char* kSideGroupNames[kCoronalGroups] = {"side_shoulder", "side_knee"};

void write_answer(std::ostringstream& o, const StepAnswer& a, const PolicyJoints& pj,
                  const char* group, const char* direction) {
  o << "  - group: " << group << "\n    direction: " << direction << "\n    rise_s: ["
    << a.rise_min_s << ", " << a.rise_max_s << "]\n    keys:\n";
  for (int i = 0; i < a.n_keys; ++i) {
    o << "      - {t_s: " << a.keys[i].t_s << ", q: {";
    bool first = true;
    for (int j = 0; j < pj.nq; ++j) {
      if (a.keys[i].dq_rad[j] == 0.0) continue;
      o << (first ? "" : ", ") << pj.names[j] << ": " << a.keys[i].dq_rad[j];
      first = false;
    }
    o << "}}\n";
  }
}
}  // namespace

std::string StepSlot::name() const {
  if (!side) return kDirNames[static_cast<int>(dir)];
  return std::string(kSideGroupNames[static_cast<int>(group)]) +
         (from == CoronalSide::kFromLeft ? " from_left" : " from_right");
}

StepAnswers& StepSlot::of(StepTable& t) const {
  return side ? t.side[static_cast<int>(group)][static_cast<int>(from)]
              : t.chest[static_cast<int>(dir)];
}

const StepAnswer* StepSlot::answer(const StepTable& t, double rise_s) const {
  return side ? t.side_answer(group, from, rise_s)
              : t.answer(dir == StepDir::kFront ? -1 : 1, rise_s);
}

void mirror_side_answers(StepTable& t, const PolicyJoints& pj) {
  for (auto& g : t.side)
    for (int k = 0; k < kMaxAnswers; ++k) {
      const StepAnswer& l = g[static_cast<int>(CoronalSide::kFromLeft)][k];
      StepAnswer& r = g[static_cast<int>(CoronalSide::kFromRight)][k];
      r = l;
      for (int i = 0; i < l.n_keys; ++i) r.keys[i].dq_rad = mirrored(pj, l.keys[i].dq_rad);
    }
}

StepTable load_step_table(const std::string& path, const PolicyJoints& pj) {
  const yaml::Fields root = yaml::Fields::load(path);
  root.known({"trigger_radps", "early_radps", "trigger_window_s", "answers"});
  StepTable t;
  t.trigger_radps = root.positive("trigger_radps");
  t.early_radps = root.number("early_radps", 0.0, t.trigger_radps);
  t.trigger_window_s = root.positive("trigger_window_s");
  const yaml::Fields answers = root.list("answers", 1);
  for (std::size_t k = 0; k < answers.size(); ++k) {
    const yaml::Fields e = answers[k];
    e.known({"group", "direction", "rise_s", "keys"});
    const std::string g =
        e.choice("group", {"chest", kSideGroupNames[0], kSideGroupNames[1]});
    const bool chest = g == "chest";
    if (!chest && e.get<std::string>("direction") != "from_left")
      e.fail("direction", "side answers are written for 'from_left' (the right side is mirrored)");
    const std::string d = chest ? e.choice("direction", {"front", "behind"}) : "from_left";
    StepAnswers& list = chest ? t.chest[d == "front" ? 0 : 1]
                              : t.side[g == kSideGroupNames[0] ? 0 : 1]
                                      [static_cast<int>(CoronalSide::kFromLeft)];
    int slot = 0;
    while (slot < kMaxAnswers && list[slot].present) ++slot;
    if (slot == kMaxAnswers)
      e.fail("direction", "more than " + std::to_string(kMaxAnswers) + " answers for '" + d + "'");
    StepAnswer& a = list[slot];
    const std::vector<double> band = e.numbers("rise_s", 2, 0.0, 10.0);
    if (!(band[0] < band[1])) e.fail("rise_s", "must be [min, max) with min < max");
    a.rise_min_s = band[0], a.rise_max_s = band[1];
    for (int o = 0; o < slot; ++o)
      if (a.rise_min_s < list[o].rise_max_s && list[o].rise_min_s < a.rise_max_s)
        e.fail("rise_s", "overlaps another answer's band for '" + g + "' '" + d + "'");
    const yaml::Fields keys = e.list("keys", 3);
    if (keys.size() > static_cast<std::size_t>(kMaxStepKeys))
      e.fail("keys", "at most " + std::to_string(kMaxStepKeys) + " keys");
    a.present = true;
    a.n_keys = static_cast<int>(keys.size());
    double t_prev = 0.0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const yaml::Fields kf = keys[i];
      kf.known({"t_s", "q"});
      StepKey& key = a.keys[i];
      key.t_s = kf.positive("t_s");
      if (!(key.t_s > t_prev)) kf.fail("t_s", "times must increase (" + yaml::fmt(key.t_s) + ")");
      t_prev = key.t_s;
      kf.at("q").each([&](const std::string& name, const yaml::Fields& v) {
        const int j = pj.index(name);
        if (j < 0) v.fail("", "no such joint");
        key.dq_rad[j] = v.finite();
        const double q = pj.standing_rad[j] + key.dq_rad[j];
        if (q < pj.lower_rad[j] || q > pj.upper_rad[j])
          v.fail("", "standing + offset = " + yaml::fmt(q) + " rad is outside the joint limits");
      });
    }
    const StepKey& last = a.keys[a.n_keys - 1];
    for (int j = 0; j < pj.nq; ++j)
      if (last.dq_rad[j] != 0.0)
        throw ConfigError(path, yaml::item(keys.path(), keys.size() - 1) + ".q",
                          "the last key must be the standing pose (no offsets), " + pj.names[j] +
                              " has " + yaml::fmt(last.dq_rad[j]));
  }
  mirror_side_answers(t, pj);
  return t;
}

std::string step_table_yaml(const StepTable& t, const PolicyJoints& pj, const std::string& header) {
  std::ostringstream o;
  o.precision(6);
  o << header << "trigger_radps: " << t.trigger_radps << "\nearly_radps: " << t.early_radps
    << "\ntrigger_window_s: " << t.trigger_window_s << "\nanswers:\n";
  for (int d = 0; d < 2; ++d)
    for (const StepAnswer& a : t.chest[d])
      if (a.present) write_answer(o, a, pj, "chest", kDirNames[d]);
  for (int g = 0; g < kCoronalGroups; ++g)
    for (const StepAnswer& a : t.side[g][static_cast<int>(CoronalSide::kFromLeft)])
      if (a.present) write_answer(o, a, pj, kSideGroupNames[g], "from_left");
  return o.str();
}

void answer_offset(const StepAnswer& a, int nq, double t_s, JointVec& dq) {
  if (a.n_keys <= 0) {
    std::fill(dq.begin(), dq.begin() + nq, 0.0);
    return;
  }
  int k = 0;
  while (k < a.n_keys && t_s > a.keys[k].t_s) ++k;
  if (k >= a.n_keys) {
    for (int j = 0; j < nq; ++j) dq[j] = a.keys[a.n_keys - 1].dq_rad[j];
    return;
  }
  const double t0 = k == 0 ? 0.0 : a.keys[k - 1].t_s;
  const double w = std::clamp((t_s - t0) / (a.keys[k].t_s - t0), 0.0, 1.0);
  for (int j = 0; j < nq; ++j) {
    const double from = k == 0 ? 0.0 : a.keys[k - 1].dq_rad[j];
    dq[j] = from + w * (a.keys[k].dq_rad[j] - from);
  }
}

int answer_part(const StepAnswer& a, double t_s) {
  if (a.n_keys < 3) return 3;
  if (t_s < a.keys[0].t_s) return 0;
  if (t_s < a.keys[1].t_s) return 1;
  if (t_s < a.keys[a.n_keys - 1].t_s) return 2;
  return 3;
}

}  // namespace poise::policy
