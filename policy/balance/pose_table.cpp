#include "policy/balance/pose_table.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>

#include "policy/balance/pelvis_shift.hpp"
#include "rt/config_error.hpp"
#include "rt/yaml_fields.hpp"

namespace poise::policy {

namespace {

constexpr const char* kBinNames[kBins] = {"soft", "medium", "hard"};

// The groups as the YAML names them: the sagittal one-sided groups and the coronal groups
// are written for the left side.
struct YamlGroup {
  const char* name;
  bool coronal;
  int index;         // SagittalGroup or CoronalGroup
  int mirror_index;  // the generated right-side group (sagittal), -1 when symmetric
};
constexpr YamlGroup kGroups[] = {
    {"chest", false, static_cast<int>(SagittalGroup::kChest), -1},
    {"shoulder", false, static_cast<int>(SagittalGroup::kShoulderLeft),
     static_cast<int>(SagittalGroup::kShoulderRight)},
    {"thigh", false, static_cast<int>(SagittalGroup::kThighLeft),
     static_cast<int>(SagittalGroup::kThighRight)},
    {"shin", false, static_cast<int>(SagittalGroup::kShinLeft),
     static_cast<int>(SagittalGroup::kShinRight)},
    {"side_shoulder", true, static_cast<int>(CoronalGroup::kShoulder), -1},
    {"side_knee", true, static_cast<int>(CoronalGroup::kKnee), -1},
};

}  // namespace

const char* to_string(MagnitudeBin b) { return kBinNames[static_cast<int>(b)]; }
const char* to_string(SagittalGroup g) {
  static const char* n[] = {"chest",       "shoulder_left", "shoulder_right", "thigh_left",
                            "thigh_right", "shin_left",     "shin_right"};
  return n[static_cast<int>(g)];
}
const char* to_string(CoronalGroup g) {
  return g == CoronalGroup::kShoulder ? "side_shoulder" : "side_knee";
}

SagittalGroup PoseTable::sagittal_group(PushRegion r) {
  switch (r) {
    case PushRegion::kR2:
      return SagittalGroup::kShoulderLeft;
    case PushRegion::kR3:
      return SagittalGroup::kShoulderRight;
    case PushRegion::kR4:
      return SagittalGroup::kThighRight;
    case PushRegion::kR6:
      return SagittalGroup::kThighLeft;
    case PushRegion::kR5:
      return SagittalGroup::kShinRight;
    case PushRegion::kR7:
      return SagittalGroup::kShinLeft;
    default:
      return SagittalGroup::kChest;
  }
}

CoronalGroup PoseTable::coronal_group(PushRegion r) {
  return r == PushRegion::kR10 ? CoronalGroup::kKnee : CoronalGroup::kShoulder;
}

JointVec mirrored(const PolicyJoints& pj, const JointVec& dq) {
  JointVec out{};
  for (int i = 0; i < pj.nq; ++i) out[pj.mirror[i]] = pj.mirror_sign[i] * dq[i];
  return out;
}

PoseTable load_pose_table(const std::string& path, const PolicyJoints& pj,
                          const model::RobotModel* model) {
  const yaml::Fields root = yaml::Fields::load(path);
  PoseTable t;
  const yaml::Fields bins = root.at("bins");
  const auto read_edges = [&](const char* key, std::array<double, 2>& e) {
    if (!bins.at(key).node().IsSequence() || bins.at(key).size() != 2)
      bins.fail(key, "needs two edges [soft|medium, medium|hard]");
    const std::vector<double> v = bins.numbers(key, 2);
    e = {v[0], v[1]};
    if (!(0 < e[0] && e[0] < e[1])) bins.fail(key, "edges must be 0 < soft|medium < medium|hard");
  };
  read_edges("sagittal_Nm", t.sag_edges_Nm_);
  read_edges("coronal_Nm", t.cor_edges_Nm_);

  const yaml::Fields poses = root.list("poses");
  std::set<std::string> seen;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const yaml::Fields e = poses[k];
    const std::string& where = e.path();
    const auto g = e.get<std::string>("group", "");
    const YamlGroup* yg = nullptr;
    for (const auto& c : kGroups)
      if (g == c.name) yg = &c;
    if (!yg) e.fail("group", "unknown group '" + g + "'");
    const auto d = e.get<std::string>("direction", "");
    int dir = -1;
    if (!yg->coronal && d == "front") dir = static_cast<int>(SagittalDir::kFront);
    if (!yg->coronal && d == "behind") dir = static_cast<int>(SagittalDir::kBehind);
    if (yg->coronal && d == "from_left") dir = static_cast<int>(CoronalSide::kFromLeft);
    if (dir < 0)
      e.fail("direction",
             yg->coronal
                 ? "coronal entries are written for 'from_left' (the right side is mirrored)"
                 : "must be 'front' or 'behind'");
    const auto m = e.get<std::string>("magnitude", "");
    int bin = -1;
    for (int b = 0; b < kBins; ++b)
      if (m == kBinNames[b]) bin = b;
    if (bin < 0) e.fail("magnitude", "must be soft, medium or hard");
    const std::string key = g + "/" + d + "/" + m;
    if (!seen.insert(key).second) e.fail("", "duplicate entry " + key);

    JointVec dq{};
    if (e.has("pelvis") || e.has("lift_m")) {
      if (!model) e.fail("pelvis", "needs the robot model (IK)");
      PelvisShift sh;
      const std::pair<const char*, double*> fields[] = {{"x_m", &sh.x_m},
                                                        {"y_m", &sh.y_m},
                                                        {"z_m", &sh.z_m},
                                                        {"roll_rad", &sh.roll_rad},
                                                        {"pitch_rad", &sh.pitch_rad}};
      e.at("pelvis").each([&](const std::string& f, const yaml::Fields& v) {
        bool ok = false;
        for (const auto& [name, dst] : fields)
          if (f == name) *dst = v.finite(), ok = true;
        if (!ok) v.fail("", "unknown field (x_m, y_m, z_m, roll_rad, pitch_rad)");
      });
      e.at("lift_m").each([&](const std::string& f, const yaml::Fields& v) {
        if (f != "left" && f != "right") v.fail("", "left or right");
        sh.lift_m[f == "left" ? kLegLeft : kLegRight] = v.finite();
      });
      dq = pelvis_shift_offsets(*model, pj, sh, path, where);
    }
    e.at("both").each([&](const std::string& slot, const yaml::Fields& v) {
      int s = -1;
      for (int i = 0; i < kLegSlots; ++i)
        if (slot == model::leg_joint_name(i)) s = i;
      if (s < 0) v.fail("", "not a leg joint slot");
      const double x = v.finite();
      // Through the mirror so that "both" means the symmetric motion of the two legs.
      dq[pj.leg[kLegLeft][s]] += x;
      dq[pj.leg[kLegRight][s]] += pj.mirror_sign[pj.leg[kLegLeft][s]] * x;
    });
    e.at("q").each([&](const std::string& name, const yaml::Fields& v) {
      const int i = pj.index(name);
      if (i < 0) v.fail("", "no such joint");
      dq[i] += v.finite();
    });
    for (int i = 0; i < pj.nq; ++i) {
      const double q = pj.standing_rad[i] + dq[i];
      if (q < pj.lower_rad[i] || q > pj.upper_rad[i])
        throw ConfigError(
            path, where + " " + pj.names[i],
            "standing + offset = " + std::to_string(q) + " rad is outside the joint limits");
    }
    const auto b = static_cast<MagnitudeBin>(bin);
    if (yg->coronal) {
      const auto cg = static_cast<CoronalGroup>(yg->index);
      t.coronal_mut(cg, CoronalSide::kFromLeft, b) = dq;
      t.coronal_mut(cg, CoronalSide::kFromRight, b) = mirrored(pj, dq);
    } else {
      const auto sd = static_cast<SagittalDir>(dir);
      t.sagittal_mut(static_cast<SagittalGroup>(yg->index), sd, b) = dq;
      if (yg->mirror_index >= 0)
        t.sagittal_mut(static_cast<SagittalGroup>(yg->mirror_index), sd, b) = mirrored(pj, dq);
    }
  }
  for (const auto& c : kGroups) {
    for (int dir = 0; dir < (c.coronal ? 1 : 2); ++dir) {
      for (int b = 0; b < kBins; ++b) {
        const std::string key = std::string(c.name) + "/" +
                                (c.coronal ? "from_left" : (dir == 0 ? "front" : "behind")) + "/" +
                                kBinNames[b];
        if (!seen.count(key)) throw ConfigError(path, "poses", "no entry for " + key);
      }
    }
  }
  return t;
}

std::string pose_table_yaml(const PoseTable& t, const PolicyJoints& pj) {
  std::ostringstream o;
  o.precision(6);
  o << "# Balancing poses: offsets from the standing pose (rad); format in docs/policy.md.\n"
    << "bins:\n  sagittal_Nm: [" << t.sag_edges_Nm_[0] << ", " << t.sag_edges_Nm_[1] << "]\n"
    << "  coronal_Nm: [" << t.cor_edges_Nm_[0] << ", " << t.cor_edges_Nm_[1] << "]\nposes:\n";
  const auto row = [&](const char* g, const char* d, int b, const JointVec& dq) {
    o << "  - {group: " << g << ", direction: " << d << ", magnitude: " << kBinNames[b] << ", q: {";
    bool first = true;
    for (int i = 0; i < pj.nq; ++i) {
      if (dq[i] == 0.0) continue;
      o << (first ? "" : ", ") << pj.names[i] << ": " << dq[i];
      first = false;
    }
    o << "}}\n";
  };
  for (const auto& c : kGroups) {
    for (int dir = 0; dir < (c.coronal ? 1 : 2); ++dir) {
      for (int b = 0; b < kBins; ++b) {
        const auto mb = static_cast<MagnitudeBin>(b);
        if (c.coronal)
          row(c.name, "from_left", b,
              t.coronal(static_cast<CoronalGroup>(c.index), CoronalSide::kFromLeft, mb));
        else
          row(c.name, dir == 0 ? "front" : "behind", b,
              t.sagittal(static_cast<SagittalGroup>(c.index), static_cast<SagittalDir>(dir), mb));
      }
    }
  }
  return o.str();
}

}  // namespace poise::policy
