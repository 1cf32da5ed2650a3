// ringtune::MpiDistributor: the Distributor (ringtune/eval/distributor.h) over an MPI
// communicator, for ringtune-mpi. Every collective here is called by every rank of the
// communicator in the same order, because every rank runs the same deterministic search.
//
// Messages: an evaluation's per-scenario Metrics travel as bytes (MPI_BYTE; the ranks of a job
// share one binary and one architecture), so the gathered values are the bits each rank
// computed. Nothing is reduced by MPI: every reduction is ringtune's own, in scenario order.
#pragma once

#include <mpi.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ringtune/eval/distributor.h"

namespace ringtune {

class MpiDistributor : public Distributor {
 public:
  /// Over `comm` (not owned). `ranks_per_run` > 0: the size of the rank groups that
  /// independent work goes to; 0: the automatic rule (GroupCount).
  MpiDistributor(MPI_Comm comm, int ranks_per_run);
  ~MpiDistributor() override;
  MpiDistributor(const MpiDistributor&) = delete;
  MpiDistributor& operator=(const MpiDistributor&) = delete;

  /// Sets the group size for independent work (0: automatic); before any collective.
  void set_ranks_per_run(int k) { ranks_per_run_ = k; }

  int size() const override { return size_; }
  int rank() const override { return rank_; }

  Evaluation Evaluate(const Batch& batch, const AggregationSpec& aggregation, const Gains& gains,
                      int threads, const ResidualSettings* residual_settings) override;
  std::vector<Evaluation> EvaluateEach(const Batch& batch, const AggregationSpec& aggregation,
                                       const std::vector<Gains>& list, int threads) override;
  bool Any(bool local) override;
  std::string Broadcast(const std::string& text) override;
  std::vector<std::string> RunIndependent(
      size_t n, const std::function<std::string(size_t job, Distributor* group)>& job,
      std::vector<char>* ran) override;

  /// How many rank groups n independent work items go to: with ranks_per_run k > 0,
  /// max(1, size / k); automatically, min(size, n) (each group as large as the ranks allow).
  int GroupCount(size_t n) const;
  /// The group of rank r when there are g groups: contiguous, sizes differing by at most one.
  static int GroupOf(int r, int size, int g) {
    return static_cast<int>(static_cast<long>(r) * g / size);
  }

 private:
  /// The distributor of this rank's group when there are g groups (made once per g).
  MpiDistributor* Group(int g);
  /// Every rank's `mine` concatenated in rank order, on every rank.
  std::string AllGather(const std::string& mine);

  MPI_Comm comm_;
  int size_ = 1, rank_ = 0, ranks_per_run_ = 0;
  std::map<int, std::pair<MPI_Comm, std::unique_ptr<MpiDistributor>>> groups_;
};

}  // namespace ringtune
