// Front points from a Pareto report: `ringtune pick` and the --from-report/--point options of
// simulate and evaluate share this one selector.
//
// Selectors: --point knee | baseline | ID (an evaluation id, the table's "id" column);
// --where 'NAME OP VALUE,...' (every comparison must hold; OP is <, <=, >, >=, == or !=;
// NAME an objective of the report, a gain, settled (VALUE may be "all"), settled_fraction,
// feasible, dominates_baseline or id); --minimise NAME picks the smallest among the matches.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ringtune/config/config.h"

namespace ringtune {

/// One point of a report: the baseline or a front point.
struct ReportPoint {
  long index = -1;        ///< index into "pareto"; -1 for the baseline
  long id = -1;           ///< evaluation id; -1 for the baseline
  Gains gains;
  std::vector<double> objectives;  ///< reported values, in the report's objectives order
  long settled = 0;
  bool feasible = true;
  bool dominates_baseline = false;
  bool knee = false;
  std::vector<std::string> flags;
  std::string Label() const;      ///< "pareto[3] (evaluation 117)" or "the baseline"
};

/// A ringtune.pareto/1 report (written by tune or sanity), or one family of a
/// ringtune.compare/1 report (written by compare), read for its points.
struct PointReport {
  std::string path;
  std::string family;     ///< the compare report's family read ("" for a Pareto report)
  nlohmann::json config;  ///< the resolved config the run used
  std::vector<std::string> objectives;
  long scenarios = 0;
  ReportPoint baseline;
  std::vector<ReportPoint> front;
  long knee = -1;         ///< index into front, -1 if none
  std::string knee_rule;  ///< knee.rule, "" if the report has none
  /// hypervolume.normalization.scales in objectives order (the knee's normalisation: a
  /// minimised objective f over its scale); empty if the report has none.
  std::vector<double> scales;
};

/// Reads (bounded, ReadInputFile) and checks a report; UsageError naming the file and the field
/// on a bad one. `family` (--family) selects a family of a compare report: its front, knee,
/// baseline and normalisation, and its config (the report's config with the family's
/// search_space as tuner and its reference.feedforward). A compare report without `family`
/// is refused with the list of its families, and `family` with a Pareto report is refused.
PointReport ReadPointReport(const std::string& path, const std::string& family = "");
/// ReadPointReport() of a report's text; `path` names it in messages. Every field the points
/// are read from is checked against what tune and sanity write: every gain present and
/// finite, objectives >= 0, settled within [0, scenarios], ids of evaluations, booleans and
/// flags of their type, config an object. UsageError naming the JSON path, value and rule.
PointReport ParsePointReport(const std::string& text, const std::string& path,
                             const std::string& family = "");

struct PointSelector {
  std::string point;     ///< knee | baseline | ID; "" = not given
  std::string where;
  std::string minimise;
  std::string family;    ///< --family NAME: the family of a compare report; "" = none
  bool given() const { return !point.empty() || !where.empty() || !minimise.empty(); }
};

/// Registers --point, --where, --minimise (and --minimize) and --family.
void AddPointSelectorOptions(CLI::App* cmd, PointSelector* s);

/// The points the selector picks, in front order. With no selector, the knee. --point gives
/// exactly one; --minimise gives exactly one (the first in front order among equals);
/// --where alone gives every match. UsageError naming the value and the rule when nothing
/// matches or a name or value is wrong.
std::vector<const ReportPoint*> SelectPoints(const PointReport& report, const PointSelector& s);

/// SelectPoints(), which must give exactly one point: with several, UsageError listing them
/// and naming --minimise, --point and (if `all_hint`) --all.
const ReportPoint& SelectOnePoint(const PointReport& report, const PointSelector& s,
                                  bool all_hint = false);

/// The report's config with --set overrides applied and `gains` as its gains.
Config ConfigFromReport(const PointReport& report, const std::vector<std::string>& sets,
                        const Gains* gains);

/// The config of a command that takes CONFIG or --from-report REPORT (simulate, evaluate).
/// Without a report: LoadConfig(config, sets), and `inputs` is the config's file. With one:
/// the report's config with `sets`, and `inputs` is the report; if `select`, its gains are
/// those of the point the selector picks, announced on stderr as "COMMAND: POINT of REPORT".
/// `chosen`, if given, receives the point picked (its label and objectives) and the report's
/// objective names.
struct ChosenPoint {
  bool given = false;  ///< a point of a report was picked
  std::string label;   ///< ReportPoint::Label()
  std::vector<std::string> objectives;
  std::vector<double> values;  ///< the report's objective values of the point
};
Config CommandConfig(const char* command, const std::string& config,
                     const std::string& from_report, const std::vector<std::string>& sets,
                     const PointSelector& selector, bool select,
                     std::vector<std::string>* inputs, ChosenPoint* chosen = nullptr);

/// "mu1=..,mu2=..,k=..,k2=..,k3=..,vref_max=.." with every value the shortest text that reads
/// back to the same double (vref_max=null: no cap), as --gains reads it.
std::string GainsListText(const Gains& g);

}  // namespace ringtune
