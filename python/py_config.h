// The binding's Config class: a loaded config and its resolved batch, with the simulate(),
// evaluate() and tune() that ringtune_module.cc binds, and load_config()'s Config from a source.
#pragma once

#include <memory>
#include <utility>

#include "python/convert.h"
#include "ringtune/ringtune.h"

namespace ringtune {
namespace python {

/// A loaded, validated config and its resolved scenario batch (immutable).
class PyConfig {
 public:
  explicit PyConfig(Config config)
      : config_(std::move(config)), batch_(std::make_shared<const Batch>(config_)) {}

  const Config& config() const { return config_; }
  const Batch& batch() const { return *batch_; }

  py::dict Simulate(py::handle gains, py::handle scenario, py::handle every) const;
  py::dict Evaluate(py::handle gains, py::handle threads) const;
  py::object Tune(py::handle budget, py::handle seed, py::handle threads,
                  py::handle progress) const;
  py::dict Sensitivity(py::handle gains, py::handle steps, py::handle threads) const;
  py::dict Verify(py::handle gains, py::handle scenarios, py::handle seed,
                  py::handle reported_settled, py::handle reported_scenarios,
                  py::handle threads) const;
  py::object Compare(py::handle budget, py::handle seed, py::handle threads,
                     py::handle progress) const;
  py::object Sanity(py::handle budget, py::handle seed, py::handle threads,
                    py::handle progress) const;

 private:
  size_t ScenarioIndex(py::handle scenario) const;

  Config config_;
  std::shared_ptr<const Batch> batch_;
};

/// Registers the pthread_atfork handler that records a fork after this process used several
/// threads (called once, at import).
void InstallForkHandler();

/// `threads`, or 1 with a RuntimeWarning in a child forked after its parent ran several
/// threads (GNU OpenMP cannot start threads there). Records that several threads are used.
int UsableThreads(int threads);

PyConfig LoadConfigArgument(py::handle source, py::handle overrides_arg);

}  // namespace python
}  // namespace ringtune
