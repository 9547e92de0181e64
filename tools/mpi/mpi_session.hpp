#pragma once
// MPI for the lifetime of a tool's main() (mpirun -np N poise-ga ..., poise-campaign ...).
// Initialises MPI only when the process was started by an MPI launcher (Open MPI's or a PMI/PMIx
// one), so a plain run never touches MPI and is one rank of one.

#include <string>
#include <vector>

namespace poise {

class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return active_; }
  // Collective: rank 0 gets every rank's string in rank order, the others an empty list.
  // Without MPI: {mine}.
  std::vector<std::string> gather_to_root(const std::string& mine) const;
  // Collective: every rank gets every rank's string in rank order. Without MPI: {mine}.
  std::vector<std::string> all_gather(const std::string& mine) const;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  bool active_ = false;
  int rank_ = 0;
  int size_ = 1;
};

}  // namespace poise
