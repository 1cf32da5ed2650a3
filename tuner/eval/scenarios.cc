#include "ringtune/eval/scenarios.h"

#include <fmt/format.h>

#include "ringtune/config/json.h"

namespace ringtune {

namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// The fixed draw index of every generated field.
enum Draw : std::uint64_t {
  kDrawOffset = 0,        // 0, 1, 2
  kDrawSpeed = 3,
  kDrawHeading = 4,
  kDrawKind = 5,
  kDrawLeaderSpeed = 6,
  kDrawChi0 = 7,
  kDrawAmplitude = 8,
  kDrawPeriod = 9,
  kDrawTurnRate = 10,
  kDrawWind = 11,         // 11, 12, 13
  kDrawGustAmplitude = 14,  // 14, 15, 16
  kDrawGustFrequency = 17,  // 17, 18, 19
  kDrawGustPhase = 20,      // 20, 21, 22
  kDrawRingRadius = 23,
  kDrawUbar = 24,           // 24, 25, 26
};

}  // namespace

double UniformDraw(std::uint64_t seed, std::uint64_t index, std::uint64_t draw) {
  const std::uint64_t h = SplitMix64(SplitMix64(SplitMix64(seed) ^ index) ^ draw);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

ScenarioSpec GenerateScenario(const Config& config, const GeneratorSpec& g, long index) {
  const auto seed = static_cast<std::uint64_t>(g.seed);
  const auto i = static_cast<std::uint64_t>(index);
  auto u = [&](std::uint64_t draw) { return UniformDraw(seed, i, draw); };
  auto axis = [&](const Range3& r, int a, std::uint64_t draw) {
    return Range{r.lo[a], r.hi[a]}.Lerp(u(draw + a));
  };

  ScenarioSpec s = BaseScenario(config);
  s.name = fmt::format("{}-{}", g.name, index);

  // Leader: the base leader's position and gamma0, with drawn kind, speed, course, turn.
  const size_t nk = g.kinds.size();
  size_t kind = static_cast<size_t>(u(kDrawKind) * static_cast<double>(nk));
  if (kind >= nk) kind = nk - 1;
  s.leader.kind = g.kinds[kind];
  if (s.leader.kind == LeaderKind::kSturn) s.leader.gamma0 = 0.0;
  s.leader.speed = g.leader_speed.Lerp(u(kDrawLeaderSpeed));
  s.leader.chi0 = g.chi0.Lerp(u(kDrawChi0));
  s.leader.amplitude = g.amplitude.Lerp(u(kDrawAmplitude));
  s.leader.period = g.period.Lerp(u(kDrawPeriod));
  s.leader.turn_rate = g.turn_rate.Lerp(u(kDrawTurnRate));

  // Follower: an offset in the leader frame, a speed and a heading error.
  s.follower = FollowerSpec{};
  s.follower.has_position = false;
  s.follower.has_offset = true;
  for (int a = 0; a < 3; ++a) s.follower.offset[a] = axis(g.offset, a, kDrawOffset);
  s.follower.speed = g.speed.Lerp(u(kDrawSpeed));
  s.follower.heading_error = g.heading_error.Lerp(u(kDrawHeading));

  // Disturbance: constant wind plus a sinusoidal gust per axis with a drawn phase.
  s.disturbance = Disturbance{};
  for (int a = 0; a < 3; ++a) {
    s.disturbance.constant[a] = axis(g.wind, a, kDrawWind);
    s.disturbance.gust_amplitude[a] = axis(g.gust_amplitude, a, kDrawGustAmplitude);
    s.disturbance.gust_frequency[a] = g.gust_frequency.Lerp(u(kDrawGustFrequency + a));
    s.disturbance.gust_phase[a] = 2.0 * M_PI * u(kDrawGustPhase + a);
  }

  if (g.ring_radius.lo > 0.0) s.ring_radius = g.ring_radius.Lerp(u(kDrawRingRadius));
  if (g.ubar.lo[0] > 0.0) {
    for (int a = 0; a < 3; ++a) s.ubar[a] = axis(g.ubar, a, kDrawUbar);
  }
  return s;
}

std::vector<ScenarioSpec> ResolveScenarios(const Config& config) {
  std::vector<ScenarioSpec> out;
  if (config.scenarios.include_base) out.push_back(BaseScenario(config));
  for (const ScenarioSpec& s : config.scenarios.explicit_list) out.push_back(s);
  for (const GeneratorSpec& g : config.scenarios.generators) {
    for (long i = 0; i < g.count; ++i) out.push_back(GenerateScenario(config, g, i));
  }
  return out;
}

nlohmann::json ScenarioJson(const ScenarioSpec& s) {
  const LeaderParams& l = s.leader;
  nlohmann::json leader = {{"kind", LeaderKindName(l.kind)},
                           {"position", {l.position.x(), l.position.y(), l.position.z()}},
                           {"speed", l.speed},
                           {"chi0", l.chi0}};
  if (l.kind != LeaderKind::kSturn) leader["gamma0"] = l.gamma0;
  if (l.kind == LeaderKind::kSturn) leader["amplitude"] = l.amplitude, leader["period"] = l.period;
  if (l.kind == LeaderKind::kTurn) leader["turn_rate"] = l.turn_rate;
  auto v3 = [](const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  nlohmann::json follower = {{"speed", s.follower.speed},
                             {"heading_error", s.follower.heading_error},
                             {"climb_error", s.follower.climb_error}};
  if (s.follower.has_offset) follower["offset"] = v3(s.follower.offset);
  if (s.follower.has_position) follower["position"] = v3(s.follower.position);
  return {{"name", s.name},
          {"leader", leader},
          {"follower", follower},
          {"disturbance",
           {{"constant", v3(s.disturbance.constant)},
            {"gust_amplitude", v3(s.disturbance.gust_amplitude)},
            {"gust_frequency", v3(s.disturbance.gust_frequency)},
            {"gust_phase", v3(s.disturbance.gust_phase)}}},
          {"ring_radius", s.ring_radius},
          {"ubar", v3(s.ubar)}};
}

std::string ScenarioTable(const std::vector<ScenarioSpec>& scenarios) {
  std::string t = fmt::format("{:>4}  {:<14} {:<8} {:>6} {:>6} {:>8} {:>6}  {:<22} {:>6} {:>6}  "
                              "{:<20} {:<14} {:>5}  {}\n",
                              "#", "name", "leader", "V", "chi0", "A/rate", "P", "follower",
                              "speed", "hdg", "wind", "gust amp", "Rr", "ubar");
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const ScenarioSpec& s = scenarios[i];
    const LeaderParams& l = s.leader;
    std::string turn = "-", period = "-";
    if (l.kind == LeaderKind::kSturn) turn = fmt::format("{:.3f}", l.amplitude);
    if (l.kind == LeaderKind::kSturn) period = fmt::format("{:.1f}", l.period);
    if (l.kind == LeaderKind::kTurn) turn = fmt::format("{:.4f}", l.turn_rate);
    const Vec3& f = s.follower.has_offset ? s.follower.offset : s.follower.position;
    const Vec3& w = s.disturbance.constant;
    const Vec3& g = s.disturbance.gust_amplitude;
    t += fmt::format(
        "{:>4}  {:<14} {:<8} {:>6.2f} {:>6.3f} {:>8} {:>6}  {:<22} {:>6.2f} {:>6.3f}  {:<20} "
        "{:<14} {:>5.2f}  {}\n",
        i, Printable(s.name), LeaderKindName(l.kind), l.speed, l.chi0, turn, period,
        fmt::format("{}({:.1f},{:.1f},{:.1f})", s.follower.has_offset ? "L" : "I", f.x(), f.y(),
                    f.z()),
        s.follower.speed, s.follower.heading_error,
        fmt::format("({:.2f},{:.2f},{:.2f})", w.x(), w.y(), w.z()),
        fmt::format("({:.2f},{:.2f},{:.2f})", g.x(), g.y(), g.z()), s.ring_radius,
        fmt::format("({:g},{:g},{:g})", s.ubar.x(), s.ubar.y(), s.ubar.z()));
  }
  t += "follower: L(...) = offset in the leader frame, I(...) = inertial position, m; V m/s; "
       "angles rad; wind and gust m/s^2; Rr m; ubar m/s^2\n";
  return t;
}

}  // namespace ringtune
