// The bad-input corpus, tests/data/bad/NN_name.json: every malformed config is refused by the
// real binary, by `simulate` and by `tune`, with exit status 2, nothing on stdout, nothing
// written, and exactly one message on stderr that names the JSON path, the value and the rule.
//
// Every file of the directory must be in the table below, and every entry must have its file,
// so the corpus and the expectations cannot drift apart. "{FILE}" in a message stands for the
// config path as given on the command line.
#include <gtest/gtest.h>

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <set>
#include <string>
#include <vector>

#include "cli_util.h"

namespace ringtune_test {
namespace {

struct BadInput {
  const char* file;     ///< in tests/data/bad/
  const char* message;  ///< the text after "ringtune: config error: "
};

const BadInput kCorpus[] = {
    // Wrong types.
    {"01_wrong_type_number.json", R"(sim.dt: "fast" must be a number)"},
    {"02_wrong_type_section.json", "gains: [10,2,0.5,2,1] must be an object"},
    {"03_wrong_type_bool.json", R"(scenarios.include_base: "yes" must be true or false)"},
    {"04_wrong_type_vector.json", "leader.position: [-300,-500] must be an array of 3 numbers"},
    // Missing required fields.
    {"05_constraint_without_max.json", "tuner.constraints[0].max: missing required field"},
    {"06_bounds_without_min.json",
     "tuner.bounds.mu1.min: missing required field (bounds need both min and max)"},
    // Unknown keys and typos.
    {"07_unknown_key.json", "sim.zzzzzz: unknown key"},
    {"08_typo_leader_speed.json", R"(leader.sped: unknown key (did you mean "speed"?))"},
    {"09_typo_tuner_budget.json", R"(tuner.budjet: unknown key (did you mean "budget"?))"},
    {"10_typo_top_level.json", R"(gainz: unknown key (did you mean "gains"?))"},
    // Zero or negative limits, radii, steps and horizons.
    {"11_zero_ubar.json", "controller.ubar[1]: 0 must be > 0"},
    {"12_negative_ubar.json", "controller.ubar[2]: -5 must be > 0"},
    {"13_zero_radius.json", "ring.radius: 0 must be > 0"},
    {"14_negative_radius.json", "ring.radius: -10 must be > 0"},
    {"15_zero_dt.json", "sim.dt: 0 must be > 0"},
    {"16_negative_T.json", "sim.T: -60 must be > 0"},
    {"17_dt_greater_than_T.json", "sim.dt: 2 must be <= sim.T (1)"},
    {"18_T_not_multiple_of_dt.json", "sim.T: 1.005 must be a whole multiple of sim.dt (0.01)"},
    {"19_too_many_steps.json",
     "sim.T: 1000 gives 1000000000 steps of sim.dt, more than the limit of 1e8"},
    // Search bounds and fixed gains.
    {"20_bounds_min_above_max.json", "tuner.bounds.mu1: min 5 > max 1"},
    {"21_fixed_outside_bounds.json", "tuner.fixed.mu2: 50 is outside tuner.bounds.mu2 [0, 20]"},
    {"22_fixed_gain_breaks_gain_rule.json", "tuner.fixed.k: 0 must be > 0"},
    {"23_fixed_vref_max_outside_bounds.json",
     "tuner.fixed.vref_max: 50 is outside tuner.bounds.vref_max [1, 20]"},
    {"24_log_bound_at_zero.json", "tuner.bounds.mu2.min: 0 must be > 0 for a log-scale gain"},
    // Non-finite and out-of-range numbers.
    {"25_nan_string.json", R"(gains.mu1: "NaN" must be a number (NaN and Inf are not allowed))"},
    {"26_inf_string.json",
     R"(sim.T: "Infinity" must be a number (NaN and Inf are not allowed))"},
    {"27_nan_literal.json",
     "{FILE}: not valid JSON: parse error at line 1, column 19: syntax error while parsing "
     "value - invalid literal; last read: '\"mu1\": N' (NaN and Infinity are not JSON numbers; "
     "every number must be finite)"},
    {"28_number_too_large.json", "sim.T: 1e400 must be a finite number (too large for a double)"},
    {"29_number_too_large_in_array.json",
     "controller.ubar[1]: -1e400 must be a finite number (too large for a double)"},
    // Scenario batches and names.
    {"30_empty_batch.json",
     "scenarios: the batch is empty (include_base is false and there are no explicit scenarios "
     "or generators)"},
    {"31_unknown_leader_kind.json", R"(leader.kind: "zigzag" must be one of straight, sturn, turn)"},
    {"32_leader_kind_typo.json",
     R"(leader.kind: "strait" must be one of straight, sturn, turn (did you mean "straight"?))"},
    {"33_unknown_generator_leader_kind.json",
     R"(scenarios.generators[0].leader.kinds[1]: "circle" must be one of straight, sturn, turn)"},
    {"34_unknown_nlopt_algorithm.json",
     R"(tuner.nlopt.algorithm: "LN_BOBYQ" is not an NLopt algorithm (did you mean "LN_BOBYQA"?))"},
    {"35_gradient_nlopt_algorithm.json",
     R"(tuner.nlopt.algorithm: "LD_MMA" needs gradients, which ringtune does not provide (use an LN_ or GN_ algorithm))"},
    {"36_unknown_objective.json",
     R"(tuner.objectives[0]: "settling_tme" is not a metric (did you mean "settling_time"?))"},
    {"37_unknown_constraint_metric.json",
     R"(tuner.constraints[0].metric: "overshot" is not a metric (did you mean "overshoot"?))"},
    {"38_unknown_aggregation_key.json",
     R"(aggregation.overshot: unknown key (did you mean "overshoot"?))"},
    {"39_unknown_aggregation_kind.json",
     "aggregation.overshoot: unknown aggregation 'median' (expected mean, max or cvar:ALPHA "
     "with 0 < ALPHA <= 1)"},
    // Contradictory or impossible constraints.
    {"40_two_bounds_on_one_metric.json",
     R"(tuner.constraints[1].metric: "overshoot" is already bounded by tuner.constraints[0] (max 1); give one bound per metric)"},
    {"41_negative_constraint_max.json", "tuner.constraints[0].max: -1 must be >= 0"},
    {"42_every_gain_fixed.json", "tuner: every gain is fixed; nothing to tune"},
    // Not a config at all.
    {"43_not_json.json",
     "{FILE}: not valid JSON: parse error at line 1, column 1: syntax error while parsing value "
     "- invalid literal; last read: 'r'"},
    {"44_truncated.json",
     "{FILE}: not valid JSON: parse error at line 2, column 1: syntax error while parsing "
     "object key - unexpected end of input; expected string literal"},
    {"45_empty.json",
     "{FILE}: empty config (a config is a JSON object; {} gives the paper's defaults)"},
    {"46_root_array.json", R"(config: [{"sim":{"dt":0.01}}] must be a JSON object)"},
    {"47_duplicate_key.json",
     R"({FILE}: duplicate key "dt" in sim (a key may appear only once in an object))"},
    {"48_duplicate_top_level_key.json",
     R"({FILE}: duplicate key "gains" in the top-level object (a key may appear only once in an object))"},
    {"49_deep_nesting.json",
     "{FILE}: sim[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]...: nested deeper "
     "than 64 levels"},
    {"50_invalid_utf8.json",
     "{FILE}: not valid JSON: parse error at line 1, column 11: syntax error while parsing "
     "value - invalid string: ill-formed UTF-8 byte; last read: '\"\xEF\xBF\xBD'"},
    // Rules across fields.
    {"51_position_and_offset.json", "follower.offset: give either position or offset, not both"},
    {"52_field_of_another_leader_kind.json",
     "leader.turn_rate: applies to leader kind turn only, not to straight"},
    {"53_generator_count_zero.json", "scenarios.generators[0].count: 0 must be in [1, 100000]"},
    {"54_generator_interval_reversed.json",
     "scenarios.generators[0].follower.speed: min 30 > max 20"},
    {"55_explicit_scenario_unknown_key.json",
     R"(scenarios.explicit[0].ring_radus: unknown key (did you mean "ring_radius"?))"},
    // Unreadable: as root (the tests run as root in CI) chmod 000 does not stop reading, so a
    // directory stands in for an unreadable file; see also MissingAndUnreadableFiles below.
    {"56_directory.json", "cannot read config '{FILE}': Is a directory"},
    // compare.families and the reference section.
    {"57_compare_family_unknown.json",
     R"(compare.families[1]: "damped_fff" must be one of gradient, damped, damped_ff, gradient_ff (did you mean "damped_ff"?))"},
    {"58_compare_family_twice.json",
     R"(compare.families[2]: "damped" is listed twice (also at [0]); each family may appear once)"},
    {"59_compare_one_family.json",
     R"(compare.families: ["damped"] must name 2 to 4 families (1 given))"},
    {"60_compare_five_families.json",
     R"(compare.families: ["gradient", "damped", "damped_ff", "gradient_ff", "damped"] must name 2 to 4 families (5 given))"},
    {"61_compare_families_not_array.json",
     R"(compare.families: "damped" must be a non-empty array of names)"},
    {"62_feedforward_not_bool.json", R"(reference.feedforward: "yes" must be true or false)"},
    {"63_reference_unknown_key.json",
     R"(reference.feed_forward: unknown key (did you mean "feedforward"?))"},
};

std::string BadDir() { return std::string(RINGTUNE_TEST_DATA) + "/bad"; }

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

/// The names in a directory (not . and ..).
std::set<std::string> Entries(const std::string& dir) {
  std::set<std::string> names;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n != "." && n != "..") names.insert(n);
    }
    closedir(d);
  }
  return names;
}

/// Expects `ringtune simulate PATH` and `ringtune tune PATH --out ...` both to refuse the config
/// with `message` (already expanded), exit 2, print nothing on stdout and write nothing.
void ExpectRefused(const std::string& config_arg, const std::string& extra,
                   const std::string& message) {
  const std::string expected = "ringtune: config error: " + message + "\n";
  {
    SCOPED_TRACE("simulate");
    const CommandResult r = RunRingtune("simulate " + config_arg + extra);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, expected);
  }
  {
    SCOPED_TRACE("tune");
    const std::string scratch = ScratchDir("bad-tune");
    const CommandResult r =
        RunRingtune("tune " + config_arg + extra + " --budget 2 --out " + scratch + "/r.json");
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, expected);
    EXPECT_TRUE(Entries(scratch).empty()) << "tune wrote into " << scratch;
  }
}

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, RefusedWithExactMessage) {
  const std::string path = BadDir() + "/" + GetParam().file;
  ExpectRefused("'" + path + "'", "", Replace(GetParam().message, "{FILE}", path));
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInputTest, ::testing::ValuesIn(kCorpus),
                         [](const auto& info) {
                           std::string name = info.param.file;
                           name = name.substr(0, name.find('.'));
                           for (char& c : name) {
                             if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

TEST(BadInputCorpus, EveryFileHasAnExpectationAndEveryExpectationAFile) {
  std::set<std::string> table;
  for (const BadInput& b : kCorpus) {
    EXPECT_TRUE(table.insert(b.file).second) << "listed twice: " << b.file;
  }
  const std::set<std::string> files = Entries(BadDir());
  EXPECT_GE(files.size(), 30u);
  for (const std::string& f : files) EXPECT_EQ(table.count(f), 1u) << "not in the table: " << f;
  for (const std::string& f : table) EXPECT_EQ(files.count(f), 1u) << "no such file: " << f;
}

TEST(BadInputCorpus, MissingAndUnreadableFiles) {
  const std::string missing = BadDir() + "/does_not_exist.json";
  ExpectRefused(missing, "", "cannot read config '" + missing + "': No such file or directory");

  // A path through a regular file, and a symlink loop: unreadable even for root.
  const std::string through = BadDir() + "/01_wrong_type_number.json/x.json";
  ExpectRefused(through, "", "cannot read config '" + through + "': Not a directory");
  const std::string dir = ScratchDir("bad-loop");
  const std::string loop = dir + "/loop.json";
  ASSERT_EQ(symlink(loop.c_str(), loop.c_str()), 0);
  ExpectRefused(loop, "", "cannot read config '" + loop + "': Too many levels of symbolic links");

  // Without root, a file without read permission.
  if (geteuid() != 0) {
    const std::string locked = dir + "/locked.json";
    WriteText(locked, "{}");
    ASSERT_EQ(chmod(locked.c_str(), 0), 0);
    ExpectRefused(locked, "", "cannot read config '" + locked + "': Permission denied");
  }
}

struct BadOverride {
  const char* name;
  const char* sets;     ///< shell text after `CONFIG`
  const char* message;  ///< the text after "ringtune: config error: "
};

// --set goes through the same validation as the file; these are the override-only paths.
const BadOverride kOverrides[] = {
    {"IndexTooLargeForAnInteger", "--set controller.ubar.99999999999999999999=1",
     "--set controller.ubar.99999999999999999999: controller.ubar is an array of 3, index "
     "'99999999999999999999' is not in it"},
    {"NumberTooLarge", "--set gains.mu1=1e400",
     "gains.mu1: 1e400 must be a finite number (too large for a double)"},
    {"DuplicateKeyInValue", "--set 'gains={\"mu1\": 1, \"mu1\": 2}'",
     R"(--set gains: duplicate key "mu1" in gains (a key may appear only once in an object))"},
    {"InvalidUtf8", "--set \"$(printf 'name=\\377')\"", "--set name: not valid UTF-8"},
    {"TypoInPath", "--set gains.mu=1", R"(gains.mu: unknown key (did you mean "mu1"?))"},
    {"NoValue", "--set gains.mu1", "--set gains.mu1: expected path=value"},
};

class BadOverrideTest : public ::testing::TestWithParam<BadOverride> {};

TEST_P(BadOverrideTest, RefusedWithExactMessage) {
  ExpectRefused("builtin:paper_case2_damped", std::string(" ") + GetParam().sets,
                GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(Overrides, BadOverrideTest, ::testing::ValuesIn(kOverrides),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace ringtune_test
