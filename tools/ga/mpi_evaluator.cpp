#include "tools/ga/mpi_evaluator.hpp"

#include <mpi.h>

#include <stdexcept>
#include <vector>

namespace poise::ga {

MpiEvaluator::MpiEvaluator(const MpiSession& session, ThreadEvaluator& local)
    : rank_(session.rank()), size_(session.size()), local_(local) {
  if (!session.active()) throw std::logic_error("MpiEvaluator: MPI is not initialised");
}

void MpiEvaluator::evaluate(const Problem& problem, const Eigen::MatrixXd& X,
                            std::uint64_t first_eval_id, Eigen::VectorXd& f) {
  const Eigen::Index n = X.cols();
  X_ = X;
  MPI_Bcast(X_.data(), static_cast<int>(X_.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);

  // Rank r owns columns [n*r/size, n*(r+1)/size).
  std::vector<int> counts(static_cast<std::size_t>(size_)), offsets(counts.size());
  for (int r = 0; r < size_; ++r) {
    const auto begin = n * r / size_;
    const auto end = n * (r + 1) / size_;
    offsets[static_cast<std::size_t>(r)] = static_cast<int>(begin);
    counts[static_cast<std::size_t>(r)] = static_cast<int>(end - begin);
  }
  const Eigen::Index begin = offsets[static_cast<std::size_t>(rank_)];
  const Eigen::Index end = begin + counts[static_cast<std::size_t>(rank_)];
  f_local_.resize(n);
  local_.evaluate_range(problem, X_, first_eval_id, begin, end, f_local_);

  f.resize(n);
  MPI_Allgatherv(f_local_.data() + begin, static_cast<int>(end - begin), MPI_DOUBLE, f.data(),
                 counts.data(), offsets.data(), MPI_DOUBLE, MPI_COMM_WORLD);
}

}  // namespace poise::ga
