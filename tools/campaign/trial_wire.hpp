#pragma once
// Trial results between MPI ranks (run_trials under mpirun): each rank's share as CBOR, every
// field of TrialResult (trial.hpp) exactly (CBOR keeps doubles bit for bit, NaN included), so the
// gathered results equal those of one process. Not RT.

#include <string>
#include <utility>
#include <vector>

#include "tools/campaign/trial.hpp"

namespace poise::campaign {

// (spec index into the campaign's list, result) pairs.
std::string encode_results(const std::vector<std::pair<std::size_t, TrialResult>>& results);
std::vector<std::pair<std::size_t, TrialResult>> decode_results(const std::string& bytes);

}  // namespace poise::campaign
