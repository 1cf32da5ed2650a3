/// \file
/// ringtune::eval: where a batch's evaluations run when there is more than one process.
///
/// A Distributor is a group of processes (MPI ranks, see tuner/mpi/) that run the same search in
/// lockstep: every rank executes the same deterministic driver code, and each evaluation is a
/// collective call that returns the same Evaluation on every rank. So the search needs no
/// master: its decisions are the same everywhere because its inputs are. Only rank 0 writes.
///
/// Two levels of parallelism, both deterministic:
///  - Evaluate(): the batch is cut into fixed contiguous scenario ranges, one per rank
///    (SliceOf), each run with OpenMP; the per-scenario metrics are gathered in index order and
///    reduced on every rank as Evaluate() in batch.h does. The result is bit-identical to
///    ringtune::Evaluate() whatever the rank and thread counts.
///  - EvaluateEach() and RunIndependent(): work items that do not depend on each other
///    (candidates of a design or refinement step, the search runs of the compare families) go
///    to rank groups by index, and their results come back in index order.
///
/// A null Distributor* everywhere in ringtune means "this process alone".
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "ringtune/eval/batch.h"

namespace ringtune {

/// A group of processes that evaluate together (see the file comment). ringtune has one
/// implementation, over MPI, in ringtune-mpi; a host program may write its own.
class Distributor {
 public:
  virtual ~Distributor() = default;

  /// The number of ranks in this group, >= 1.
  virtual int size() const = 0;
  /// This process's rank in the group, in [0, size()) (0: the one that writes).
  virtual int rank() const = 0;

  /// ringtune::Evaluate() over the group: collective, the same result on every rank.
  virtual Evaluation Evaluate(const Batch& batch, const AggregationSpec& aggregation,
                              const Gains& gains, int threads,
                              const ResidualSettings* residual_settings) = 0;
  /// ringtune::EvaluateEach() over the group: collective, out[i] for list[i] on every rank.
  virtual std::vector<Evaluation> EvaluateEach(const Batch& batch,
                                               const AggregationSpec& aggregation,
                                               const std::vector<Gains>& list, int threads) = 0;

  /// True on every rank if `local` is true on any (collective): how the ranks agree to stop.
  virtual bool Any(bool local) = 0;
  /// Rank 0's `text` on every rank (collective).
  virtual std::string Broadcast(const std::string& text) = 0;

  /// Runs jobs 0..n-1 that do not depend on each other: job k on rank group k mod G, with
  /// that group's Distributor (a job may call its collectives). Returns, on every rank, each
  /// job's string in job order; (*ran)[k] is true where this rank ran job k. Collective.
  virtual std::vector<std::string> RunIndependent(
      size_t n, const std::function<std::string(size_t job, Distributor* group)>& job,
      std::vector<char>* ran) = 0;
};

/// ringtune::Evaluate(), over `d`'s ranks when `d` is not null: the one place that chooses.
inline Evaluation EvaluateOn(Distributor* d, const Batch& batch, const AggregationSpec& aggregation,
                             const Gains& gains, int threads,
                             const ResidualSettings* residual_settings = nullptr) {
  return d != nullptr ? d->Evaluate(batch, aggregation, gains, threads, residual_settings)
                      : Evaluate(batch, aggregation, gains, threads, residual_settings);
}

/// The scenario range [first, last) of rank r of `ranks` over n scenarios: contiguous, in
/// index order, sizes differing by at most one.
inline void SliceOf(size_t n, int r, int ranks, size_t* first, size_t* last) {
  *first = n * static_cast<size_t>(r) / static_cast<size_t>(ranks);
  *last = n * static_cast<size_t>(r + 1) / static_cast<size_t>(ranks);
}

}  // namespace ringtune
