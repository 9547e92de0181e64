#pragma once
// Where an optimised cell goes in the balance policy's pose table (policy/balance/pose_table.hpp,
// config/policy/pose_table.yaml, docs/policy.md): an entry (group, direction, magnitude) as the
// table's YAML names it. `poise-ga poses` starts from a base table loaded by the policy's own
// loader, replaces the entries it optimised and writes the result with the policy's own writer,
// so the file it writes is one the policy loads.
//
// A cell's push must be one the policy would answer with its entry: a region of the entry's
// group, from the entry's direction, and a peak torque about the feet inside the magnitude's bin
// of the base table (the bins are in the same N·m). One-sided groups are written for the left
// side and coronal ones for a push from the left, as in the table; the loader mirrors them.

#include <span>
#include <string>
#include <vector>

#include "drivers/sim/push_spec.hpp"
#include "drivers/sim/sim_config.hpp"
#include "policy/balance/policy_joints.hpp"
#include "policy/balance/pose_table.hpp"
#include "tools/ga/sim_pose_problem.hpp"

namespace poise::ga {

struct TableEntry {
  std::string group;      // chest shoulder thigh shin side_shoulder side_knee
  std::string direction;  // front behind (sagittal groups) | from_left (coronal groups)
  std::string magnitude;  // soft medium hard

  std::string name() const { return group + "_" + direction + "_" + magnitude; }
};

// The table's 30 written entries, in the order the policy writes them.
std::vector<TableEntry> all_table_entries();

// Throws ConfigError(file, field, reason) for an entry the table does not have, or a push that
// the policy would not answer with this entry.
void check_table_entry(const TableEntry& entry, const sim::PushSpec& push,
                       const sim::SimConfig& sim, const policy::PoseTable& base,
                       const std::string& file, const std::string& field);

// The entry's offsets from standing (the left-side / from-left entry, as written).
const policy::JointVec& table_entry(const policy::PoseTable& table, const TableEntry& entry);

// Sets the entry to the pose `q_rad` (absolute angles of `joints`, the other joints at standing)
// and its mirrored right-side twin, as the policy's loader would from the written entry.
void set_table_entry(policy::PoseTable& table, const policy::PolicyJoints& pj,
                     const TableEntry& entry, std::span<const PoseJoint> joints,
                     std::span<const double> q_rad);

}  // namespace poise::ga
