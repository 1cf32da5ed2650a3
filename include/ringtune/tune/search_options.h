/// \file
/// The search's own settings, in the shape of Ceres's Solver::Options: every constant the
/// drivers use is a field here with its default, and IsValid() checks them all in one place.
/// The config's tuner section says what to search (objectives, bounds, budget, drivers, seed);
/// these say how the drivers work, and the defaults are the tested ones.
///
/// \code
///   ringtune::TuneOptions options;
///   options.search.refine_batch = 16;  // wider batches for more threads
///   ringtune::TuneSummary s = ringtune::Tune(config, options);
/// \endcode
#pragma once

#include <string>

namespace ringtune {

/// How the drivers search (TuneOptions::search): every constant of the search, with its
/// default. Tune() checks IsValid() first and throws InvalidArgument naming a bad field.
struct SearchOptions {
  // ---- The refinement (RunRefine) ----
  /// Candidates per batch, evaluated in parallel, >= 1.
  long refine_batch = 8;
  /// The Gaussian step's scale, a fraction of each coordinate's range, at the start and at the
  /// end of the budget (linear in the share spent); start >= end, both finite and > 0.
  double sigma_start = 0.05;
  double sigma_end = 0.01;  ///< the scale at the end of the budget (see sigma_start)
  /// The Gaussian step's scale while fewer than three parents allow no differential step,
  /// finite and > 0.
  double sigma_few_parents = 0.05;
  /// Draws per local slot, of which the surrogate screen keeps one (1: no screen), >= 1.
  int screen_draws = 8;
  /// The most front points the refinement works with; past it, a spread subset. >= 1.
  long max_front = 256;
  /// Slots of a batch given to global candidates while less than half the budget is spent (at
  /// most; >= 0 and < refine_batch), the uniform draws each screens, and of those the ones whose
  /// hypervolume gain is computed.
  long global_slots = 3;
  long global_draws = 64;      ///< uniform draws each global slot screens, >= 1
  long global_finalists = 8;   ///< of those, the ones whose hypervolume gain is computed, >= 1
  /// The global prediction's optimism: a lower confidence bound this many spreads wide
  /// (finite, >= 0).
  double optimism = 1.0;
  /// Parents while no point is feasible: the evaluations of least constraint violation. >= 1.
  long infeasible_parents = 16;
  /// Evaluations the surrogate is fitted to (those nearest the front), >= 1.
  long surrogate_points = 200;
  /// The surrogate models log(min(f, surrogate_clip) + surrogate_floor) of each normalised
  /// objective f. Finite and > 0.
  double surrogate_floor = 0.01;
  double surrogate_clip = 20.0;  ///< see surrogate_floor; finite and > 0
  /// An infeasible training point lags the front by this much more per unit of violation
  /// (finite, >= 0).
  double violation_lag = 1.0;
  /// The constraint model is fitted to each relative excess clipped to this magnitude
  /// (finite, > 0).
  double excess_clip = 4.0;
  /// A candidate whose predicted total violation is at most this is taken as feasible
  /// (finite, >= 0).
  double feasible_slack = 0.02;
  /// Training points closer than this (scaled coordinates) to a better one are left out
  /// (finite, >= 0).
  double min_spacing = 1e-4;
  /// Batches between relearnings of the surrogate's coordinate scales (>= 1) up to batch
  /// 8 relearn_every; after a later batch b the next relearning is b / 4 batches later. And the
  /// training points (nearest the front) their leave-one-out search uses.
  long relearn_every = 4;
  long scale_probes = 100;  ///< training points of the scales' leave-one-out search, >= 1

  // ---- NLopt (RunNlopt) ----
  /// Restarts of a run that converges with budget left (from its best point), >= 0.
  int nlopt_max_restarts = 3;

  /// True if every field is in its range; otherwise false, with the field, its value and the
  /// rule in *error (e.g. "refine_batch: 0 must be >= 1").
  bool IsValid(std::string* error) const;
};

}  // namespace ringtune
