/// \file
/// How a caller asks a running search to stop: a token over a flag the caller owns (a signal
/// handler, a GUI button, a Python KeyboardInterrupt check). The search polls it before each
/// evaluation and, once it is set, ends with StopReason::kInterrupted and a partial summary.
#pragma once

#include <atomic>

namespace ringtune {

/// A view of a caller's stop flag (TuneOptions::stop). Copyable; reading it is thread-safe
/// (an atomic load), so the flag may be set from another thread or a signal handler.
class StopToken {
 public:
  /// A token that never asks to stop.
  StopToken() = default;
  /// A token that asks to stop once *flag is true. The flag must outlive the search.
  explicit StopToken(const std::atomic<bool>* flag) : flag_(flag) {}

  /// True once the flag is set (never for a default token).
  bool requested() const { return flag_ != nullptr && flag_->load(std::memory_order_relaxed); }

 private:
  const std::atomic<bool>* flag_ = nullptr;
};

/// Why a search, or one optimiser run in it, ended early.
enum class StopReason {
  kNone,         ///< it did not: the drivers finished
  kBudget,       ///< the evaluation budget (or the run's share of it) was spent
  kInterrupted,  ///< the StopToken asked to stop
  kError,        ///< an exception out of an evaluation (rethrown to the caller)
  kConverged,    ///< the search ended with budget left: its drivers proposed nothing new
};

/// "", "budget", "interrupted", "error" or "converged" (the report's "stop" and
/// "termination" texts).
inline const char* StopReasonName(StopReason r) {
  switch (r) {
    case StopReason::kBudget: return "budget";
    case StopReason::kInterrupted: return "interrupted";
    case StopReason::kError: return "error";
    case StopReason::kConverged: return "converged";
    case StopReason::kNone: break;
  }
  return "";
}

}  // namespace ringtune
