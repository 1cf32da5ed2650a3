/// \file
/// ringtune's public C++ API: `#include <ringtune/ringtune.h>` and link ringtune::ringtune.
///
/// Modules, each a library of its own (ringtune::NAME), depending only on those above it:
/// \code{.unparsed}
///   core        the closed-loop model and the fixed-step RK4 simulator (Eigen only)
///   objectives  streaming metrics and their aggregation over scenarios
///   config      the config schema, validation (IsValid), loading, --set overrides, builtins,
///               the JSON reader and file output (the output-path policy, atomic writes)
///   eval        scenarios, Plant assembly and the parallel batch evaluation
///   tune        the tuning problem, archive, journal, drivers; Tune / Compare / Sanity
///   report      JSON reports and text tables built from the summaries
/// \endcode
///
/// A session:
/// \code
///   ringtune::Config config = ringtune::LoadConfig("builtin:paper_case2_damped");
///   ringtune::Plant plant = ringtune::MakePlant(config, ringtune::BaseScenario(config));
///   double peak = 0.0;  // the largest ring error of the run, m
///   ringtune::Simulate(plant, config.gains,
///                      [&](const ringtune::Sample& s) { peak = std::max(peak, s.ring_error); });
///   ringtune::Batch batch(config);
///   ringtune::Evaluation e = ringtune::Evaluate(batch, config.aggregation, config.gains, 2);
///   ringtune::TuneSummary summary = ringtune::Tune(config);
/// \endcode
///
/// Errors are ringtune::Error subclasses: ConfigError, IoError, OutputError, ResumeError,
/// InvalidArgument, InternalError.
#pragma once

/// \namespace ringtune
/// Every public type and function of ringtune; the modules are listed on the main page.

#include "ringtune/core/leader.h"
#include "ringtune/core/model.h"
#include "ringtune/core/ring.h"
#include "ringtune/core/simulate.h"
#include "ringtune/core/types.h"
#include "ringtune/objectives/aggregate.h"
#include "ringtune/objectives/metrics.h"
#include "ringtune/objectives/residuals.h"
#include "ringtune/config/config.h"
#include "ringtune/config/errors.h"
#include "ringtune/config/io.h"
#include "ringtune/config/json.h"
#include "ringtune/config/version.h"
#include "ringtune/eval/batch.h"
#include "ringtune/eval/plant.h"
#include "ringtune/eval/scenarios.h"
#include "ringtune/eval/trace.h"
#include "ringtune/tune/compare.h"
#include "ringtune/tune/drivers.h"
#include "ringtune/tune/problem.h"
#include "ringtune/tune/sanity.h"
#include "ringtune/tune/sensitivity.h"
#include "ringtune/tune/tune.h"
#include "ringtune/tune/verify.h"
#include "ringtune/report/checks.h"
#include "ringtune/report/report.h"
