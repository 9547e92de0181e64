#include "tools/ga/policy_table_entry.hpp"

#include <cmath>

#include "rt/config_error.hpp"

namespace poise::ga {

namespace {

using policy::CoronalGroup;
using policy::CoronalSide;
using policy::MagnitudeBin;
using policy::SagittalDir;
using policy::SagittalGroup;

// The table's groups as its YAML names them (pose_table.cpp), the push region that selects each
// (PoseTable::sagittal_group / coronal_group for the left-side region) and, for the one-sided
// sagittal groups, the generated right-side twin.
struct GroupDef {
  const char* name;
  bool coronal;
  int index;         // SagittalGroup or CoronalGroup
  int mirror_index;  // right-side twin (sagittal), -1 when none
  int region;        // R1..R10
};
constexpr GroupDef kGroups[] = {
    {"chest", false, static_cast<int>(SagittalGroup::kChest), -1, 1},
    {"shoulder", false, static_cast<int>(SagittalGroup::kShoulderLeft),
     static_cast<int>(SagittalGroup::kShoulderRight), 2},
    {"thigh", false, static_cast<int>(SagittalGroup::kThighLeft),
     static_cast<int>(SagittalGroup::kThighRight), 6},
    {"shin", false, static_cast<int>(SagittalGroup::kShinLeft),
     static_cast<int>(SagittalGroup::kShinRight), 7},
    {"side_shoulder", true, static_cast<int>(CoronalGroup::kShoulder), -1, 9},
    {"side_knee", true, static_cast<int>(CoronalGroup::kKnee), -1, 10},
};
constexpr const char* kBins[] = {"soft", "medium", "hard"};

struct Resolved {
  const GroupDef* group = nullptr;
  int dir = -1;  // SagittalDir or CoronalSide
  int bin = -1;
};

Resolved resolve(const TableEntry& e) {
  Resolved r;
  for (const GroupDef& g : kGroups) {
    if (e.group == g.name) r.group = &g;
  }
  if (r.group && !r.group->coronal && e.direction == "front") {
    r.dir = static_cast<int>(SagittalDir::kFront);
  }
  if (r.group && !r.group->coronal && e.direction == "behind") {
    r.dir = static_cast<int>(SagittalDir::kBehind);
  }
  if (r.group && r.group->coronal && e.direction == "from_left") {
    r.dir = static_cast<int>(CoronalSide::kFromLeft);
  }
  for (int b = 0; b < policy::kBins; ++b) {
    if (e.magnitude == kBins[b]) r.bin = b;
  }
  return r;
}

Resolved resolve_or_throw(const TableEntry& e) {
  const Resolved r = resolve(e);
  if (!r.group || r.dir < 0 || r.bin < 0) {
    throw std::invalid_argument("not a pose table entry: " + e.name());
  }
  return r;
}

}  // namespace

std::vector<TableEntry> all_table_entries() {
  std::vector<TableEntry> out;
  for (const GroupDef& g : kGroups) {
    const std::vector<std::string> dirs = g.coronal ? std::vector<std::string>{"from_left"}
                                                    : std::vector<std::string>{"front", "behind"};
    for (const std::string& d : dirs) {
      for (const char* b : kBins) out.push_back({g.name, d, b});
    }
  }
  return out;
}

void check_table_entry(const TableEntry& e, const sim::PushSpec& push, const sim::SimConfig& sim,
                       const policy::PoseTable& base, const std::string& file,
                       const std::string& field) {
  const Resolved r = resolve(e);
  if (!r.group) {
    throw ConfigError(file, field + ".group",
                      "'" + e.group +
                          "' is not a pose table group (chest shoulder thigh shin "
                          "side_shoulder side_knee)");
  }
  if (r.dir < 0) {
    throw ConfigError(file, field + ".direction",
                      r.group->coronal
                          ? "coronal entries are written for 'from_left' (the loader mirrors them)"
                          : "must be 'front' or 'behind'");
  }
  if (r.bin < 0) throw ConfigError(file, field + ".magnitude", "must be soft, medium or hard");
  if (push.region != r.group->region) {
    throw ConfigError(file, field + ".push",
                      "group " + e.group + " is answered to pushes on R" +
                          std::to_string(r.group->region) + ", not " +
                          sim::push_region_name(push.region));
  }
  const sim::PushRegionDef& region = sim.regions[static_cast<std::size_t>(push.region - 1)];
  const double from_deg = std::fmod(
      std::fmod(push.has_from ? push.from_deg : region.default_from_deg, 360.0) + 360.0, 360.0);
  const double want_deg = e.direction == "front" ? 0.0 : (e.direction == "behind" ? 180.0 : 90.0);
  if (std::abs(from_deg - want_deg) > 1e-9) {
    throw ConfigError(file, field + ".push",
                      "entry direction " + e.direction + " needs a push from " +
                          std::to_string(want_deg) + " deg, this one comes from " +
                          std::to_string(from_deg));
  }
  double peak_Nm = 0.0;
  if (push.kind == sim::PushMagnitude::kTorqueNm) {
    peak_Nm = push.value;
  } else if (push.kind == sim::PushMagnitude::kPreset) {
    const sim::PushPreset& p = push.preset == "soft" ? sim.soft : sim.medium;
    peak_Nm = region.sagittal ? p.sagittal_Nm : p.coronal_Nm;
  } else {
    throw ConfigError(file, field + ".push",
                      "give the magnitude as <x>Nm or a preset: the entry's bin is in N·m about "
                      "the feet");
  }
  const std::array<double, 2>& edges = r.group->coronal ? base.cor_edges_Nm_ : base.sag_edges_Nm_;
  const MagnitudeBin bin =
      r.group->coronal ? base.coronal_bin(peak_Nm) : base.sagittal_bin(peak_Nm);
  if (static_cast<int>(bin) != r.bin) {
    throw ConfigError(file, field + ".push",
                      "peak " + std::to_string(peak_Nm) + " N·m falls in the table's '" +
                          policy::to_string(bin) + "' bin (edges " + std::to_string(edges[0]) +
                          ", " + std::to_string(edges[1]) + " N·m), not '" + e.magnitude + "'");
  }
}

const policy::JointVec& table_entry(const policy::PoseTable& t, const TableEntry& e) {
  const Resolved r = resolve_or_throw(e);
  const auto bin = static_cast<MagnitudeBin>(r.bin);
  if (r.group->coronal) {
    return t.coronal(static_cast<CoronalGroup>(r.group->index), CoronalSide::kFromLeft, bin);
  }
  return t.sagittal(static_cast<SagittalGroup>(r.group->index), static_cast<SagittalDir>(r.dir),
                    bin);
}

void set_table_entry(policy::PoseTable& t, const policy::PolicyJoints& pj, const TableEntry& e,
                     std::span<const PoseJoint> joints, std::span<const double> q_rad) {
  const Resolved r = resolve_or_throw(e);
  policy::JointVec dq{};
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const int i = pj.index(joints[k].name);
    if (i < 0) throw std::invalid_argument("the policy has no joint " + joints[k].name);
    dq[static_cast<std::size_t>(i)] = q_rad[k] - pj.standing_rad[static_cast<std::size_t>(i)];
    if (joints[k].mirror_index >= 0) {  // mirror_legs: the twin follows, as in the sim
      const auto m = static_cast<std::size_t>(pj.mirror[static_cast<std::size_t>(i)]);
      dq[m] = pj.mirror_sign[m] * dq[static_cast<std::size_t>(i)];
    }
  }
  const auto bin = static_cast<MagnitudeBin>(r.bin);
  if (r.group->coronal) {
    const auto g = static_cast<CoronalGroup>(r.group->index);
    t.coronal_mut(g, CoronalSide::kFromLeft, bin) = dq;
    t.coronal_mut(g, CoronalSide::kFromRight, bin) = policy::mirrored(pj, dq);
  } else {
    const auto d = static_cast<SagittalDir>(r.dir);
    t.sagittal_mut(static_cast<SagittalGroup>(r.group->index), d, bin) = dq;
    if (r.group->mirror_index >= 0) {
      t.sagittal_mut(static_cast<SagittalGroup>(r.group->mirror_index), d, bin) =
          policy::mirrored(pj, dq);
    }
  }
}

}  // namespace poise::ga
