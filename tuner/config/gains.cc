// The gain registry (names, order, access by index) and gains as JSON.
#include <string>

#include "ringtune/config/config.h"
#include "tuner/config/config_io.h"
#include "ringtune/config/json.h"
#include "tuner/config/sections.h"

namespace ringtune {

const char* GainName(int i) { return GainNameImpl(i); }

double GainAt(const Gains& g, int i) {
  switch (i) {
    case 0: return g.mu1;
    case 1: return g.mu2;
    case 2: return g.k;
    case 3: return g.k2;
    case 4: return g.k3;
    default: return g.vref_max;
  }
}

void SetGain(Gains* g, int i, double value) {
  switch (i) {
    case 0: g->mu1 = value; break;
    case 1: g->mu2 = value; break;
    case 2: g->k = value; break;
    case 3: g->k2 = value; break;
    case 4: g->k3 = value; break;
    default: g->vref_max = value; break;
  }
}

Gains GainsFromJson(const nlohmann::json& object, const Gains& base, const std::string& path) {
  if (!object.is_object()) throw ConfigError(path + ": " + Show(object) + " must be an object");
  Gains g = base;
  JsonReader reader(&object, path);
  VisitGains(&reader, &g);
  reader.Finish();
  return g;
}

Gains GainsFromJsonText(const std::string& text, const Gains& base, const std::string& where) {
  nlohmann::json obj;
  try {
    obj = ParseJsonText(text, where);
  } catch (const JsonSyntaxError&) {
    throw JsonSyntaxError(where + ": not valid JSON");
  }
  if (!obj.is_object()) throw ConfigError(where + ": " + Show(obj) + " must be an object");
  try {
    return GainsFromJson(obj, base, "");
  } catch (const ConfigError& e) {
    throw ConfigError(where + ": " + e.what());
  }
}

nlohmann::json GainsJson(const Gains& gains) {
  nlohmann::json j = nlohmann::json::object();
  Gains g = gains;
  JsonWriter writer(&j);
  VisitGains(&writer, &g);
  return j;
}

const char* DriverName(DriverKind d) {
  switch (d) {
    case DriverKind::kCeres: return "ceres";
    case DriverKind::kDesign: return "design";
    case DriverKind::kRefine: return "refine";
    case DriverKind::kNlopt: break;
  }
  return "nlopt";
}

const char* CompareFamilyName(CompareFamily f) {
  for (const auto& n : kCompareFamilies) {
    if (n.second == f) return n.first;
  }
  return "?";
}

bool IsGradientFamily(CompareFamily f) {
  return f == CompareFamily::kGradient || f == CompareFamily::kGradientFf;
}

bool IsFeedForwardFamily(CompareFamily f) {
  return f == CompareFamily::kDampedFf || f == CompareFamily::kGradientFf;
}

bool ParseDriverKind(const std::string& name, DriverKind* kind) {
  if (name == "nlopt") *kind = DriverKind::kNlopt;
  else if (name == "ceres") *kind = DriverKind::kCeres;
  else return false;
  return true;
}

}  // namespace ringtune
