// SchemaWriter: the schema and the reference rows it makes of the section visitors agree with
// each other and with the rules the visitors declare.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tuner/config/schema.h"

namespace ringtune {
namespace {

/// The schema node of a reference path ("tuner.constraints[].max"), or nullptr.
const nlohmann::json* NodeOf(const nlohmann::json& schema, const std::string& path) {
  const nlohmann::json* node = &schema;
  size_t start = 0;
  while (start <= path.size()) {
    size_t end = path.find('.', start);
    if (end == std::string::npos) end = path.size();
    std::string key = path.substr(start, end - start);
    bool items = false;
    if (key.size() > 2 && key.compare(key.size() - 2, 2, "[]") == 0) {
      key.resize(key.size() - 2);
      items = true;
    }
    if (!node->contains("properties") || !(*node)["properties"].contains(key)) return nullptr;
    node = &(*node)["properties"][key];
    if (items) {
      if (!node->contains("items")) return nullptr;
      node = &(*node)["items"];
    }
    start = end + 1;
  }
  return node;
}

TEST(ConfigSchemaWriter, EveryReferenceRowIsOneKeyOfTheSchema) {
  const nlohmann::json schema = nlohmann::json::parse(ConfigSchemaText());
  const std::vector<KeyRow> rows = ConfigKeyRows();
  ASSERT_GT(rows.size(), 150u);
  std::set<std::string> seen;
  for (const KeyRow& r : rows) {
    EXPECT_TRUE(seen.insert(r.path).second) << r.path << " is listed twice";
    EXPECT_NE(NodeOf(schema, r.path), nullptr) << r.path << " is not in the schema";
    EXPECT_FALSE(r.type.empty()) << r.path;
    EXPECT_FALSE(r.meaning.empty()) << r.path << " has no meaning";
    EXPECT_FALSE(r.default_value.empty()) << r.path;
  }
  // Every object of the schema admits no other key.
  std::vector<const nlohmann::json*> stack = {&schema};
  int objects = 0;
  while (!stack.empty()) {
    const nlohmann::json* n = stack.back();
    stack.pop_back();
    if (n->contains("properties")) {
      ++objects;
      EXPECT_EQ((*n)["additionalProperties"], false) << n->dump().substr(0, 200);
      for (const auto& p : (*n)["properties"].items()) stack.push_back(&p.value());
    }
    if (n->contains("items")) stack.push_back(&(*n)["items"]);
  }
  EXPECT_GT(objects, 30);
}

TEST(ConfigSchemaWriter, ARuleBecomesTheSchemasRangeAndTheReferencesText) {
  const nlohmann::json schema = nlohmann::json::parse(ConfigSchemaText());
  // Rule::OpenClosed(0, 0.5)
  const nlohmann::json* step = NodeOf(schema, "tuner.ceres.relative_step");
  ASSERT_NE(step, nullptr);
  EXPECT_EQ((*step)["type"], "number");
  EXPECT_EQ((*step)["exclusiveMinimum"], 0);
  EXPECT_EQ((*step)["maximum"], 0.5);
  EXPECT_FALSE(step->contains("minimum"));
  // Rule::Count(1, 1e9): an integer, its bounds JSON integers.
  const nlohmann::json* budget = NodeOf(schema, "tuner.budget");
  ASSERT_NE(budget, nullptr);
  EXPECT_EQ((*budget)["type"], "integer");
  EXPECT_TRUE((*budget)["maximum"].is_number_integer());
  EXPECT_EQ((*budget)["maximum"], 1000000000);
  // Rule::PositiveOrNone(): null is "none".
  const nlohmann::json* cap = NodeOf(schema, "gains.vref_max");
  ASSERT_NE(cap, nullptr);
  EXPECT_EQ((*cap)["type"], nlohmann::json::array({"number", "null"}));
  EXPECT_EQ((*cap)["exclusiveMinimum"], 0);
  // Rule::Closed(-π, π) on each element of an interval.
  const nlohmann::json* heading = NodeOf(schema, "scenarios.generators[].follower.heading_error");
  ASSERT_NE(heading, nullptr);
  EXPECT_EQ((*heading)["anyOf"][1]["items"]["minimum"], -M_PI);
  // Required keys, either-or keys, exclusive keys.
  EXPECT_EQ((*NodeOf(schema, "tuner.bounds.k2"))["required"],
            nlohmann::json::array({"min", "max"}));
  EXPECT_EQ((*NodeOf(schema, "sanity.thresholds[]"))["required"],
            nlohmann::json::array({"metric", "max"}));
  EXPECT_EQ((*NodeOf(schema, "tuner.constraints[]"))["anyOf"].size(), 2u);
  EXPECT_EQ((*NodeOf(schema, "follower"))["not"]["required"],
            nlohmann::json::array({"position", "offset"}));

  EXPECT_EQ(RuleText(Rule::Positive()), "> 0");
  EXPECT_EQ(RuleText(Rule::NonNegative()), ">= 0");
  EXPECT_EQ(RuleText(Rule::PositiveOrNone()), "> 0, or null (none)");
  EXPECT_EQ(RuleText(Rule::Closed(-M_PI, M_PI)), "in [-π, π]");
  EXPECT_EQ(RuleText(Rule::OpenClosed(0.0, 0.5)), "in (0, 0.5]");
  EXPECT_EQ(RuleText(Rule::Count(0, 9007199254740992.0)), "in [0, 2^53]");
  EXPECT_EQ(RuleText(Rule::Any()), "");
  EXPECT_EQ(DefaultText(nlohmann::json::array({-300.0, 0.5, 1e-6})), "[-300, 0.5, 1e-06]");
}

TEST(ConfigSchemaWriter, DefaultsAreTheLoadersDefaults) {
  const std::vector<KeyRow> rows = ConfigKeyRows();
  auto def = [&](const std::string& path) {
    for (const KeyRow& r : rows) {
      if (r.path == path) return r.default_value;
    }
    return std::string("(no row)");
  };
  const Config c = ConfigFromJson(nlohmann::json::object(), "x");
  EXPECT_EQ(def("sim.dt"), DefaultText(c.resolved["sim"]["dt"]));
  EXPECT_EQ(def("controller.ubar"), DefaultText(c.resolved["controller"]["ubar"]));
  EXPECT_EQ(def("tuner.objectives"), DefaultText(c.resolved["tuner"]["objectives"]));
  EXPECT_EQ(def("compare.gradient.vref_max"), "20");
  EXPECT_EQ(def("gains.vref_max"), "null");
  EXPECT_EQ(def("scenarios.explicit[].leader.speed"), "the top level's");
  EXPECT_EQ(def("scenarios.explicit[].follower.offset"), "the top level's");
  EXPECT_EQ(def("scenarios.explicit[].name"), "explicit-INDEX");
  EXPECT_EQ(def("follower.offset"), "— (`position` is given)");
  EXPECT_EQ(def("scenarios.generators[].count"), "16");
}

}  // namespace
}  // namespace ringtune
