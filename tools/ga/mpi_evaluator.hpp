#pragma once
// Spreads a batch over the ranks of MPI_COMM_WORLD (mpirun -np N poise-ga ...). Every rank runs
// the same optimiser with the same seed; each batch is broadcast from rank 0 (so ranks can
// never drift apart), each rank evaluates a contiguous share of the columns on its own
// threads, and the values are all-gathered, so every rank continues with the same state.
// Since candidate j is evaluation first_eval_id + j wherever it runs, the result equals the
// single-process one.

#include <string>
#include <vector>

#include "tools/ga/batch_evaluator.hpp"
#include "tools/mpi/mpi_session.hpp"
#include "tools/ga/thread_evaluator.hpp"

namespace poise::ga {

using poise::MpiSession;  // tools/mpi/mpi_session.hpp

class MpiEvaluator final : public BatchEvaluator {
 public:
  // `local` evaluates this rank's share; `session` must be active.
  MpiEvaluator(const MpiSession& session, ThreadEvaluator& local);

  std::size_t workers() const override { return local_.workers(); }
  void evaluate(const Problem& problem, const Eigen::MatrixXd& X, std::uint64_t first_eval_id,
                Eigen::VectorXd& f) override;

 private:
  int rank_, size_;
  ThreadEvaluator& local_;
  Eigen::MatrixXd X_;  // rank 0's batch, broadcast
  Eigen::VectorXd f_local_;
};

}  // namespace poise::ga
