// Regressions from fuzzing config loading (tests/fuzz/config_fuzzer.cc) and from reviewing the
// validation boundary for what a fuzzer would reach: inputs that can crash a loader, raise
// something other than ConfigError, trigger undefined behaviour (-fsanitize=undefined), or
// produce a message that cannot be embedded in JSON. Each must be a ConfigError with a
// message that is valid UTF-8.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/config/json.h"

namespace ringtune {
namespace {

/// The ConfigError message of `parse()`; fails the test on any other outcome.
template <class Parse>
std::string MessageOf(Parse parse) {
  try {
    parse();
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    // Messages reach JSON output (evaluate --stdin's "error" lines): dump() throws on invalid
    // UTF-8 unless told otherwise.
    EXPECT_NO_THROW((void)nlohmann::json(what).dump()) << what;
    return what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a ConfigError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "accepted";
  return "";
}

/// The ConfigError message of parsing `text` with `sets`.
std::string ErrorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
  return MessageOf([&] { ParseConfig(text, "fuzz", sets); });
}

// Found by the fuzzer after ~470k executions (a mutated configs/ci_sanity.json): an unknown
// algorithm name made nlopt_algorithm_from_string() return -1, stored in an nlopt_algorithm:
// "load of value 4294967295, which is not a valid value for type 'const nlopt_algorithm'".
TEST(FuzzRegressions, UnknownNloptAlgorithmIsLookedUpByName) {
  EXPECT_EQ(ErrorOf(R"({"tuner": {"nlopt": {"algorithm": "LN_BOBYQB"}}})"),
            R"(tuner.nlopt.algorithm: "LN_BOBYQB" is not an NLopt algorithm (did you mean "LN_BOBYQA"?))");
  EXPECT_EQ(ErrorOf(R"({"tuner": {"nlopt": {"local_algorithm": ""}}})"),
            R"(tuner.nlopt.local_algorithm: "" is not an NLopt algorithm)");
}

// std::stoul threw std::out_of_range ("internal error", exit 1) for an index beyond 64 bits.
TEST(FuzzRegressions, HugeArrayIndexInAnOverride) {
  EXPECT_EQ(ErrorOf("{}", {"controller.ubar.99999999999999999999=1"}),
            "--set controller.ubar.99999999999999999999: controller.ubar is an array of 3, "
            "index '99999999999999999999' is not in it");
}

// Deep nesting parsed fine (nlohmann's parser is iterative) and then overflowed the stack in
// the recursive dump() of the error message: a segfault.
TEST(FuzzRegressions, DeepNestingIsRefusedAtParseTime) {
  const int n = 100000;
  const std::string deep = std::string(n, '[') + std::string(n, ']');
  EXPECT_EQ(ErrorOf(R"({"sim": )" + deep + "}"),
            "fuzz: sim[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]...: nested deeper "
            "than 64 levels");
  EXPECT_EQ(ErrorOf("{}", {"gains.mu1=" + deep}),
            "--set gains.mu1: gains.mu1[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]...: "
            "nested deeper than 64 levels");
  // 64 levels are still parsed (and then refused for what they are).
  const std::string ok = std::string(63, '[') + std::string(63, ']');
  EXPECT_EQ(ErrorOf(R"({"name": )" + ok + "}").rfind("name: [[[[", 0), 0u);
}

// A --set value that is not valid UTF-8 became a JSON string that dump() refused
// (type_error.316: "internal error"); the resolved config would have carried it into reports.
TEST(FuzzRegressions, OverrideThatIsNotUtf8) {
  EXPECT_EQ(ErrorOf("{}", {"name=\xff"}), "--set name: not valid UTF-8");
  EXPECT_EQ(ErrorOf("{}", {"leader.kind=\xc3"}), "--set leader.kind: not valid UTF-8");
  EXPECT_EQ(ErrorOf("{}", {"gains.\xff=1"}), "--set gains.\xEF\xBF\xBD: not valid UTF-8");
}

// Show() cut long values at 57 bytes, possibly inside a multi-byte character.
TEST(FuzzRegressions, LongValuesAreCutAtACharacterBoundary) {
  std::string text = "x";  // so that byte 57 of the quoted value falls inside an é
  for (int i = 0; i < 40; ++i) text += "\xc3\xa9";  // é
  const std::string message = ErrorOf(R"({"leader": {"kind": ")" + text + R"("}})");
  std::string shown = "\"x";
  for (int i = 0; i < 27; ++i) shown += "\xc3\xa9";
  EXPECT_EQ(message, "leader.kind: " + shown + "... must be one of straight, sturn, turn")
      << message;
}

// A parse error quotes the raw bytes it read; they are replaced by U+FFFD.
TEST(FuzzRegressions, ParseErrorsQuoteInvalidBytesAsReplacementCharacters) {
  EXPECT_EQ(ErrorOf("{\"name\": \"\xff\"}"),
            "fuzz: not valid JSON: parse error at line 1, column 11: syntax error while parsing "
            "value - invalid string: ill-formed UTF-8 byte; last read: '\"\xEF\xBF\xBD'");
}

// A config name from the command line is quoted in messages; its invalid bytes are replaced.
TEST(FuzzRegressions, SourceNamesThatAreNotUtf8) {
  auto message_of = [](const std::string& source) {
    try {
      LoadConfig(source);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  EXPECT_EQ(message_of("/nonexistent/\xff.json"),
            "cannot read config '/nonexistent/\xEF\xBF\xBD.json': No such file or directory");
  const std::string builtin = message_of("builtin:\xff");
  EXPECT_EQ(builtin.rfind("unknown builtin config '\xEF\xBF\xBD' (builtin configs: ", 0), 0u)
      << builtin;
}

// An override on a root that is not an object reported "--set tuner.budget:  is an array of 1,
// index 'tuner' is not in it" (tune's --budget is an override).
TEST(FuzzRegressions, OverrideOnARootThatIsNotAnObject) {
  EXPECT_EQ(ErrorOf("[1]", {"tuner.budget=2"}), "config: [1] must be a JSON object");
  EXPECT_EQ(ErrorOf("3", {"a=1"}), "config: 3 must be a JSON object");
}

// A number beyond a double, in a file or an override, names its path.
TEST(FuzzRegressions, NumberTooLargeForADouble) {
  EXPECT_EQ(ErrorOf(R"({"scenarios": {"generators": [{"follower": {"speed": [1, 2e999]}}]}})"),
            "scenarios.generators[0].follower.speed[1]: 2e999 must be a finite number (too "
            "large for a double)");
  EXPECT_EQ(ErrorOf("-1e400"), "fuzz: -1e400 must be a finite number (too large for a double)");
  EXPECT_EQ(ErrorOf("{}", {"controller.ubar=[1, 1e400, 1]"}),
            "controller.ubar[1]: 1e400 must be a finite number (too large for a double)");
}

// The stdin fuzzer's finding: a 380-digit number was echoed whole, so the message outgrew its
// 400-byte bound. The number is clipped to 40 bytes.
TEST(FuzzRegressions, AHugeNumberIsClippedInItsMessage) {
  const std::string digits(380, '2');
  const std::string message = ErrorOf(digits);
  EXPECT_EQ(message, "fuzz: " + digits.substr(0, 37) +
                         "... must be a finite number (too large for a double)");
  EXPECT_LT(message.size(), 120u);
}

// nlohmann keeps the last of two equal keys silently; ringtune refuses them.
TEST(FuzzRegressions, DuplicateKeys) {
  EXPECT_EQ(ErrorOf(R"({"tuner": {"constraints": [{"metric": "overshoot", "max": 1, "max": 2}]}})"),
            R"(fuzz: duplicate key "max" in tuner.constraints[0] (a key may appear only once in an object))");
  EXPECT_EQ(ErrorOf(R"({"a": [{}, {"x": 1}, {"y": {"x": 1, "x": 2}}]})"),
            R"(fuzz: duplicate key "x" in a[2].y (a key may appear only once in an object))");
  // The same key in different objects is fine.
  EXPECT_NO_THROW(ParseConfig(R"({"sim": {"dt": 0.01}, "scenarios": {"explicit": [{"name": "a"},
                                 {"name": "b"}]}})", "fuzz"));
}

// A fixed gain bypassed the gains section's rules (k = 0 was tuned with).
TEST(FuzzRegressions, FixedGainsObeyTheGainRules) {
  EXPECT_EQ(ErrorOf(R"({"tuner": {"bounds": {"k2": {"min": 0, "max": 1, "log": false}},
                                 "fixed": {"k2": 0}}})"),
            "tuner.fixed.k2: 0 must be > 0");
  EXPECT_EQ(ErrorOf(R"({"tuner": {"bounds": {"vref_max": {"min": 1, "max": 20}},
                                 "fixed": {"vref_max": null}}})"),
            "tuner.fixed.vref_max: null (no cap) is outside tuner.bounds.vref_max [1, 20]");
  // Without bounds on vref_max, fixing it (to a cap or to none) is fine.
  EXPECT_NO_THROW(ParseConfig(R"({"tuner": {"fixed": {"vref_max": null}}})", "fuzz"));
  EXPECT_NO_THROW(ParseConfig(R"({"tuner": {"fixed": {"vref_max": 20}}})", "fuzz"));
}

/// The ConfigError message of reading `line` as an `evaluate --stdin` line.
std::string StdinErrorOf(const std::string& line) {
  const Gains base{10.0, 2.0, 0.5, 2.0, 1.0, kInf};
  return MessageOf([&] { (void)GainsFromJsonText(line, base, "stdin line 1"); });
}

// The stdin fuzzer's finding (CI, stop 22): a key that itself began with the line's name,
// {"stdin line 1:x": [{"k3": 1e4003}]}, made the message look as if it already named the line,
// so the name was not prefixed. Whether the message names its origin is now a flag.
TEST(FuzzRegressions, AKeyThatStartsWithTheLineNameStillGetsTheLineName) {
  EXPECT_EQ(StdinErrorOf(R"({"stdin line 1:x": [{"k3": 1e4003}]})"),
            "stdin line 1: stdin line 1:x[0].k3: 1e4003 must be a finite number (too large for "
            "a double)");
  EXPECT_EQ(StdinErrorOf(R"({"a": [{"k3": 1e4003}]})"),
            "stdin line 1: a[0].k3: 1e4003 must be a finite number (too large for a double)");
  EXPECT_EQ(StdinErrorOf("1e999"),
            "stdin line 1: 1e999 must be a finite number (too large for a double)");
}

// Long keys on the way to a huge number, a duplicate key or a deep array made messages as long
// as the keys (the depth one cut bytes, not characters). The path is clipped to 60 bytes at a
// character boundary.
TEST(FuzzRegressions, LongPathsAreClippedAtACharacterBoundary) {
  std::string key;
  for (int i = 0; i < 300; ++i) key += "\xC3\xA9";  // "é", two bytes each
  const std::string clipped = Clip(key, 60);
  ASSERT_EQ(clipped.size(), 59u);  // 28 whole characters (56 bytes), then "..."
  EXPECT_EQ(StdinErrorOf("{\"" + key + "\": 1e400}"),
            "stdin line 1: " + clipped + ": 1e400 must be a finite number (too large for a double)");
  const std::string dup = StdinErrorOf("{\"" + key + "\": {\"x\": 1, \"x\": 2}}");
  EXPECT_EQ(dup, "stdin line 1: duplicate key \"x\" in " + clipped +
                     " (a key may appear only once in an object)");
  EXPECT_EQ(StdinErrorOf("{\"" + key + "\": " + std::string(100, '[') + "}"),
            "stdin line 1: " + clipped + ": nested deeper than 64 levels");
}

}  // namespace
}  // namespace ringtune
