// The shipped paper_tune, end to end at its default budget: exactly that many
// distinct evaluations, a knee that settles everywhere, is on no bound, and dominates the
// baseline on the batch it was tuned on and on a batch of 64 scenarios it never saw.
// Labelled slow: excluded from the ASan stage.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;

const char* const kObjectives[] = {"settling_time", "overshoot", "saturation_duration",
                                   "f2_oscillation_energy"};

std::string GainsText(const nlohmann::json& g) {
  std::string s;
  for (const char* name : {"mu1", "mu2", "k", "k2", "k3"}) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%s=%.17g", s.empty() ? "" : ",", name,
                  g.at(name).get<double>());
    s += buf;
  }
  return s;
}

/// The aggregate of `gains` on an unseen batch: 64 Monte Carlo scenarios of another seed.
nlohmann::json UnseenAggregate(const std::string& dir, const std::string& tag,
                               const std::string& gains) {
  const std::string out = dir + "/" + tag + ".json";
  const auto r = RunRingtune(
      "evaluate builtin:paper_tune --threads 2 --set scenarios.generators.0.count=64 "
      "--set scenarios.generators.0.seed=9001 --set scenarios.explicit=[] "
      "--set scenarios.include_base=false --gains " + gains + " --json " + out);
  EXPECT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(out));
  EXPECT_EQ(j.at("per_scenario").size(), 64u);
  return j;
}

TEST(PaperTune, TheKneeDominatesTheBaselineOnTheBatchAndOnAnUnseenOne) {
  const std::string dir = ScratchDir("paper-tune");
  const std::string report = dir + "/r.json";
  const auto r = RunRingtune("tune builtin:paper_tune --threads 2 --out " + report);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(report));
  EXPECT_EQ(j.at("evaluations").get<long>(), 800);
  EXPECT_EQ(j.at("config").at("tuner").at("budget").get<long>(), 800);
  // The reviewed bounds hold the knee and the front but at the flat end of mu1's and k2's
  // asymptotes at 0 (their minima, where a decade more changes no objective in its fourth
  // digit): tune may warn that the knee, or a quarter of the front, sits on one of those two
  // minima, and about nothing else.
  for (const auto& w : j.at("warnings")) {
    const std::string text = w.get<std::string>();
    const bool asymptote = text.find("tuner.bounds.mu1.min") != std::string::npos ||
                           text.find("tuner.bounds.k2.min") != std::string::npos;
    EXPECT_TRUE(asymptote && text.find("at its minimum") != std::string::npos) << text;
  }
  size_t at = 0;
  long printed = 0;
  while ((at = r.err.find("tune: warning: ", at)) != std::string::npos) {
    ++printed;
    at += 1;
  }
  EXPECT_EQ(printed, static_cast<long>(j.at("warnings").size())) << r.err;

  const nlohmann::json& knee = j.at("knee");
  ASSERT_FALSE(knee.is_null());
  EXPECT_EQ(knee.at("settled").get<long>(), j.at("scenarios").get<long>());
  const nlohmann::json& base = j.at("baseline").at("objectives");
  bool strictly = false;
  for (const char* o : kObjectives) {
    const double k = knee.at("objectives").at(o).get<double>();
    const double b = base.at(o).get<double>();
    EXPECT_LE(k, b) << o;
    strictly = strictly || k < b;
  }
  EXPECT_TRUE(strictly);

  // The unseen batch.
  const nlohmann::json unseen_knee = UnseenAggregate(dir, "knee", GainsText(knee.at("gains")));
  const nlohmann::json unseen_base =
      UnseenAggregate(dir, "base", GainsText(j.at("baseline").at("gains")));
  std::printf("[measured] unseen 64-scenario batch: knee settles %ld, baseline %ld\n",
              unseen_knee.at("settled").get<long>(), unseen_base.at("settled").get<long>());
  strictly = false;
  for (const char* o : kObjectives) {
    const double k = unseen_knee.at("aggregate").at(o).get<double>();
    const double b = unseen_base.at("aggregate").at(o).get<double>();
    std::printf("[measured]   %-22s knee %.6g, baseline %.6g\n", o, k, b);
    EXPECT_LE(k, b) << o;
    strictly = strictly || k < b;
  }
  EXPECT_TRUE(strictly);
  EXPECT_GT(unseen_knee.at("settled").get<long>(), unseen_base.at("settled").get<long>());
}

}  // namespace
