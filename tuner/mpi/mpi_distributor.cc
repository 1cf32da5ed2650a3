#include "tuner/mpi/mpi_distributor.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "ringtune/config/errors.h"

namespace ringtune {

namespace {

static_assert(std::is_trivially_copyable<Metrics>::value, "Metrics travel as bytes");
static_assert(std::is_trivially_copyable<Gains>::value, "Gains travel as bytes");

// A flat byte encoding of the batch part of an Evaluation (what Evaluate() fills).
template <class T>
void Put(std::string* out, const T& v) {
  out->append(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
void PutVector(std::string* out, const std::vector<T>& v) {
  Put(out, static_cast<std::uint64_t>(v.size()));
  if (!v.empty()) out->append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

class Reader {
 public:
  explicit Reader(const std::string& s) : s_(s) {}
  bool done() const { return pos_ == s_.size(); }
  template <class T>
  T Get() {
    T v;
    Take(&v, sizeof v);
    return v;
  }
  template <class T>
  std::vector<T> GetVector() {
    std::vector<T> v(static_cast<size_t>(Get<std::uint64_t>()));
    if (!v.empty()) Take(v.data(), v.size() * sizeof(T));
    return v;
  }
  std::string GetString(size_t n) {
    if (n > s_.size() - pos_) throw InternalError("MpiDistributor: a truncated message");
    std::string out = s_.substr(pos_, n);
    pos_ += n;
    return out;
  }

 private:
  void Take(void* to, size_t n) {
    if (n > s_.size() - pos_) throw InternalError("MpiDistributor: a truncated message");
    std::memcpy(to, s_.data() + pos_, n);
    pos_ += n;
  }
  const std::string& s_;
  size_t pos_ = 0;
};

void PutEvaluation(std::string* out, const Evaluation& e) {
  Put(out, e.gains);
  PutVector(out, e.per_scenario);
  PutVector(out, e.aggregate);
  Put(out, e.scenarios);
  Put(out, e.settled);
  Put(out, e.diverged);
  PutVector(out, e.residuals);
}

Evaluation GetEvaluation(Reader* in) {
  Evaluation e;
  e.gains = in->Get<Gains>();
  e.per_scenario = in->GetVector<Metrics>();
  e.aggregate = in->GetVector<double>();
  e.scenarios = in->Get<long>();
  e.settled = in->Get<long>();
  e.diverged = in->Get<long>();
  e.residuals = in->GetVector<double>();
  return e;
}

void Check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw Error(std::string("MPI: ") + what + " failed");
}

/// Every rank's block of `unit`-byte items, gathered in rank order into `all` (which holds
/// n items). Rank r's block is SliceOf(n, r, size).
void GatherSlices(MPI_Comm comm, int size, size_t n, size_t unit, const void* mine, void* all) {
  std::vector<int> counts(static_cast<size_t>(size)), displs(static_cast<size_t>(size));
  for (int r = 0; r < size; ++r) {
    size_t first = 0, last = 0;
    SliceOf(n, r, size, &first, &last);
    counts[static_cast<size_t>(r)] = static_cast<int>((last - first) * unit);
    displs[static_cast<size_t>(r)] = static_cast<int>(first * unit);
  }
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  Check(MPI_Allgatherv(mine, counts[static_cast<size_t>(rank)], MPI_BYTE, all, counts.data(),
                       displs.data(), MPI_BYTE, comm),
        "MPI_Allgatherv (scenario slices)");
}

}  // namespace

MpiDistributor::MpiDistributor(MPI_Comm comm, int ranks_per_run)
    : comm_(comm), ranks_per_run_(ranks_per_run) {
  MPI_Comm_size(comm_, &size_);
  MPI_Comm_rank(comm_, &rank_);
}

MpiDistributor::~MpiDistributor() {
  for (auto& g : groups_) {
    g.second.second.reset();
    MPI_Comm_free(&g.second.first);
  }
}

int MpiDistributor::GroupCount(size_t n) const {
  if (ranks_per_run_ > 0) return std::max(1, size_ / ranks_per_run_);
  return static_cast<int>(std::max<size_t>(1, std::min<size_t>(static_cast<size_t>(size_), n)));
}

MpiDistributor* MpiDistributor::Group(int g) {
  auto it = groups_.find(g);
  if (it == groups_.end()) {
    MPI_Comm c;
    Check(MPI_Comm_split(comm_, GroupOf(rank_, size_, g), rank_, &c), "MPI_Comm_split");
    auto d = std::make_unique<MpiDistributor>(c, ranks_per_run_);
    it = groups_.emplace(g, std::make_pair(c, std::move(d))).first;
  }
  return it->second.second.get();
}

Evaluation MpiDistributor::Evaluate(const Batch& batch, const AggregationSpec& aggregation,
                                    const Gains& gains, int threads,
                                    const ResidualSettings* residual_settings) {
  if (size_ == 1) return ringtune::Evaluate(batch, aggregation, gains, threads, residual_settings);
  const size_t n = batch.size();
  size_t first = 0, last = 0;
  SliceOf(n, rank_, size_, &first, &last);
  const size_t per =
      residual_settings ? static_cast<size_t>(batch.ResidualsPerScenario(*residual_settings)) : 0;
  std::vector<Metrics> mine(last - first);
  std::vector<double> residuals(per * (last - first));
  batch.RunRange(gains, threads, first, last, mine.data(), residual_settings,
                 residual_settings ? residuals.data() : nullptr);
  Evaluation e;
  e.gains = gains;
  e.per_scenario.resize(n);
  GatherSlices(comm_, size_, n, sizeof(Metrics), mine.data(), e.per_scenario.data());
  if (residual_settings) {
    e.residuals.resize(n * per);
    GatherSlices(comm_, size_, n, per * sizeof(double), residuals.data(), e.residuals.data());
  }
  FinishEvaluation(aggregation, &e);
  return e;
}

std::vector<Evaluation> MpiDistributor::EvaluateEach(const Batch& batch,
                                                     const AggregationSpec& aggregation,
                                                     const std::vector<Gains>& list,
                                                     int threads) {
  const size_t n = list.size();
  const int g = GroupCount(n);
  if (g <= 1) {
    if (size_ == 1) return ringtune::EvaluateEach(batch, aggregation, list, threads);
    std::vector<Evaluation> out;
    out.reserve(n);
    for (const Gains& gains : list) out.push_back(Evaluate(batch, aggregation, gains, threads, nullptr));
    return out;
  }
  // Candidates [n j / g, n (j+1) / g) go to group j; each group's rank 0 sends its block.
  const int mine = GroupOf(rank_, size_, g);
  const size_t first = n * static_cast<size_t>(mine) / static_cast<size_t>(g);
  const size_t last = n * static_cast<size_t>(mine + 1) / static_cast<size_t>(g);
  MpiDistributor* group = Group(g);
  const std::vector<Gains> block(list.begin() + static_cast<long>(first),
                                 list.begin() + static_cast<long>(last));
  const std::vector<Evaluation> done = group->EvaluateEach(batch, aggregation, block, threads);
  std::string packed;
  if (group->rank() == 0) {
    for (const Evaluation& e : done) PutEvaluation(&packed, e);
  }
  const std::string all = AllGather(packed);
  std::vector<Evaluation> out;
  out.reserve(n);
  Reader in(all);
  while (!in.done()) out.push_back(GetEvaluation(&in));
  if (out.size() != n) throw InternalError("MpiDistributor: candidates lost in the gather");
  return out;
}

bool MpiDistributor::Any(bool local) {
  int mine = local ? 1 : 0, any = 0;
  Check(MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, comm_), "MPI_Allreduce (stop)");
  return any != 0;
}

std::string MpiDistributor::Broadcast(const std::string& text) {
  long long size = static_cast<long long>(text.size());
  Check(MPI_Bcast(&size, 1, MPI_LONG_LONG, 0, comm_), "MPI_Bcast");
  std::string out = rank_ == 0 ? text : std::string(static_cast<size_t>(size), '\0');
  if (size > 0) Check(MPI_Bcast(&out[0], static_cast<int>(size), MPI_BYTE, 0, comm_), "MPI_Bcast");
  return out;
}

std::string MpiDistributor::AllGather(const std::string& mine) {
  long long size = static_cast<long long>(mine.size());
  std::vector<long long> sizes(static_cast<size_t>(size_));
  Check(MPI_Allgather(&size, 1, MPI_LONG_LONG, sizes.data(), 1, MPI_LONG_LONG, comm_),
        "MPI_Allgather");
  std::vector<int> counts(static_cast<size_t>(size_)), displs(static_cast<size_t>(size_));
  long long total = 0;
  for (size_t r = 0; r < sizes.size(); ++r) {
    counts[r] = static_cast<int>(sizes[r]);
    displs[r] = static_cast<int>(total);
    total += sizes[r];
  }
  std::string all(static_cast<size_t>(total), '\0');
  Check(MPI_Allgatherv(mine.data(), static_cast<int>(size), MPI_BYTE, &all[0], counts.data(),
                       displs.data(), MPI_BYTE, comm_),
        "MPI_Allgatherv");
  return all;
}

std::vector<std::string> MpiDistributor::RunIndependent(
    size_t n, const std::function<std::string(size_t job, Distributor* group)>& job,
    std::vector<char>* ran) {
  ran->assign(n, 0);
  const int g = GroupCount(n);
  Distributor* group = g <= 1 ? static_cast<Distributor*>(this) : Group(g);
  const int mine = g <= 1 ? 0 : GroupOf(rank_, size_, g);
  std::string packed;  // (job, length, bytes) of each job this group ran, from its rank 0
  for (size_t k = static_cast<size_t>(mine); k < n; k += static_cast<size_t>(g)) {
    const std::string text = job(k, group);
    (*ran)[k] = 1;
    if (group->rank() == 0) {
      Put(&packed, static_cast<std::uint64_t>(k));
      Put(&packed, static_cast<std::uint64_t>(text.size()));
      packed += text;
    }
  }
  const std::string all = AllGather(packed);
  std::vector<std::string> out(n);
  std::vector<char> have(n, 0);
  Reader in(all);
  while (!in.done()) {
    const size_t k = static_cast<size_t>(in.Get<std::uint64_t>());
    const size_t len = static_cast<size_t>(in.Get<std::uint64_t>());
    if (k >= n || have[k]) throw InternalError("MpiDistributor: a job reported twice");
    out[k] = in.GetString(len);
    have[k] = 1;
  }
  for (char h : have) {
    if (!h) throw InternalError("MpiDistributor: a job's result is missing");
  }
  return out;
}

}  // namespace ringtune
