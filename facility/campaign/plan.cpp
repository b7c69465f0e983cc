#include "facility/campaign/plan.hpp"

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "common/config/config_node.hpp"

#include "common/config/config_node.hpp"
#include "facility/campaign/csv.hpp"

namespace fsvf::campaign {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The scenario's own random stream (splitmix64 sequence): same seed, same draws, any platform.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  double Uniform01() {  // [0, 1), 53 bits
    state_ += 0x9E3779B97F4A7C15ULL;
    return static_cast<double>(SplitMix64(state_) >> 11) * 0x1.0p-53;
  }
  double Normal() {  // Box-Muller
    const double u1 = 1.0 - Uniform01();  // (0, 1]
    const double u2 = Uniform01();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::uint64_t state_;
};

// Six significant digits: readable rerun commands; the rounded value is the one flown.
double Round6(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return std::strtod(buf, nullptr);
}
std::string Num(double x) { return FormatShortest(Round6(x)); }

struct Drawn {
  double number = 0.0;
  std::string text;
};

// Grid values take the next mixed-radix digit of the in-group index; the others are drawn.
Drawn Draw(const Distribution& d, Rng& rng, long& grid_rest) {
  Drawn v;
  std::size_t pick = 0;
  switch (d.kind) {
    case Distribution::Kind::kGrid:
      pick = static_cast<std::size_t>(grid_rest % static_cast<long>(d.Size()));
      grid_rest /= static_cast<long>(d.Size());
      break;
    case Distribution::Kind::kChoice:
      pick = std::min(d.Size() - 1, static_cast<std::size_t>(rng.Uniform01() * static_cast<double>(d.Size())));
      break;
    case Distribution::Kind::kUniform:
      v.number = Round6(d.lo + (d.hi - d.lo) * rng.Uniform01());
      return v;
    case Distribution::Kind::kNormal: {
      double x = d.mean;
      for (int k = 0; k < 1000; ++k) {  // rejection: a bounded normal (the bounds hold > 3 sigma or not)
        x = d.mean + d.sigma3 / 3.0 * rng.Normal();
        if (x >= d.lo && x <= d.hi) break;
        x = d.mean;
      }
      v.number = Round6(x);
      return v;
    }
  }
  if (d.texts.empty()) {
    v.number = d.numbers[pick];
  } else {
    v.text = d.texts[pick];
  }
  return v;
}

// A value of a YAML file by dotted path (vehicle: mass.mass_wet_kg, engine.thrust_max_N).
double YamlNumber(const std::string& file, const std::string& dotted) {
  (void)ConfigNode::LoadFile(file);  // the loader's checks and limits (an alias bomb must not hang a plan)
  YAML::Node n = YAML::LoadFile(file);
  std::stringstream ss(dotted);
  std::string seg;
  while (std::getline(ss, seg, '.')) {
    if (!n.IsMap() || !n[seg]) throw ConfigError(file + ": " + dotted + ": no such key (offset_from)");
    n = n[seg];
  }
  return n.as<double>();
}

struct BaseInfo {
  std::map<std::string, int> pad_index;  // name -> index in pads:
  std::map<std::string, std::pair<double, double>> pad_en;
};

BaseInfo ReadBase(const std::string& file) {
  BaseInfo b;
  (void)ConfigNode::LoadFile(file);  // the loader's checks and limits, as for every mission file
  const YAML::Node root = YAML::LoadFile(file);
  int i = 0;
  for (const YAML::Node& p : root["pads"]) {
    const std::string name = p["name"].as<std::string>();
    b.pad_index[name] = i++;
    b.pad_en[name] = {p["r_I_m"][1].as<double>(), p["r_I_m"][2].as<double>()};
  }
  return b;
}

std::string Vec(double up, double east, double north) {
  return "[" + Num(up) + ", " + Num(east) + ", " + Num(north) + "]";
}

constexpr double kLiftoffS = 7.0;  // start command 1 s + engine start 5 s + spool-up (fig9d: 6.98 s)

// Flight time estimate for *_phase parameters: liftoff ~7 s after the start command, ascent
// ~2 s + h/10 s, descent ~4 s + slant/7 s, landing phase ~8 s (fig9a: 52 s estimated, 49.5 s flown).
double EstimatedFlightS(double climb_m, double pad_m) {
  return kLiftoffS + (2.0 + climb_m / 10.0) + (4.0 + std::hypot(climb_m, pad_m) / 7.0) + 8.0;
}

// A lower bound of the touchdown time (s), under every nominal flight of a 60-point grid (climb
// 20-150 m x pad 0.5-200 m x both vehicles, revision bd036bb): the optimiser's free final time
// makes the flight 27-88 s and not smooth in (h, d), so retarget and fault times are placed on
// this bound to fall before the touchdown (the triple is the faster vehicle and sets it).
double FlightLowerBoundS(double climb_m, double pad_m) {
  return std::max(26.0, 19.8 + 0.161 * climb_m) + 0.04 * pad_m;
}

// Retargets from this phase on are "late" (the descent's last seconds or landing guidance): their
// pad is near the landing pad, inside what the divert policy accepts (docs/flight_sw.md: <= 30 m,
// > 1 m above the pad), and they come at least kLateMarginS before the bound on the touchdown
// (landing guidance descends at 0.5 m/s from 4 m: 1.75 m height at the latest).
// A far retarget (earlier phases) must come before landing guidance, which begins ~8 s before the
// touchdown (4 m at 0.5 m/s) and rejects pads > 30 m away: at most kFarMarginS before the bound.
// (Measured: with 0.85 as the threshold, 22 of 90 rows at phase 0.75 retargeted far pads inside
// landing guidance, were rightly rejected and failed the plan's expectation.)
constexpr double kLatePhase = 0.75;
constexpr double kLateMarginS = 3.5;
constexpr double kFarMarginS = 9.0;
constexpr double kG0_mps2 = 9.80665;

}  // namespace

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::uint64_t ScenarioSeed(std::uint64_t campaign_seed, int index) {
  // Mission seeds are read as integers in [0, 2e9].
  return SplitMix64(SplitMix64(campaign_seed) ^ static_cast<std::uint64_t>(index)) % 2000000000ULL;
}

std::vector<Scenario> Plan(const CampaignSpec& spec) {
  std::vector<Scenario> plan;
  std::map<std::string, BaseInfo> bases;
  int index = 0;
  const std::vector<std::string> variant_order = {"nominal", "robust", "fault"};
  const std::vector<std::string> vehicle_order = {"single", "triple"};
  for (const ClassSpec& cs : spec.classes) {
    if (bases.count(cs.base) == 0) bases[cs.base] = ReadBase(cs.base);
    const BaseInfo& base = bases[cs.base];
    for (const std::string& variant : variant_order) {
      const auto vit = cs.counts.find(variant);
      if (vit == cs.counts.end()) continue;
      const VariantSpec& vs = *std::find_if(spec.variants.begin(), spec.variants.end(),
                                            [&](const VariantSpec& v) { return v.name == variant; });
      for (const std::string& vehicle : vehicle_order) {
        const auto cit = vit->second.find(vehicle);
        if (cit == vit->second.end()) continue;
        const std::string& vfile = spec.vehicles.at(vehicle);
        const double thrust_max_N = YamlNumber(vfile, "engine.thrust_max_N");
        const double thrust_min_N = YamlNumber(vfile, "engine.thrust_min_N");
        const double weight_N = YamlNumber(vfile, "mass.mass_wet_kg") * kG0_mps2;
        const int repeats = spec.factor ? static_cast<int>(spec.factor->values.size()) : 1;
        const int count = cit->second * repeats;
        // Fault kinds this vehicle flies (enabled, listed for it), in the grid's order.
        std::vector<ParamSpec> vparams = vs.params;
        for (ParamSpec& p : vparams) {
          if (p.name != "fault_kind") continue;
          std::vector<std::string> kept;
          for (const std::string& k : p.dist.texts) {
            const auto f = vs.fault_kinds.find(k);
            const bool ok = f == vs.fault_kinds.end() ||
                            (f->second.enabled && std::find(f->second.vehicles.begin(), f->second.vehicles.end(),
                                                            vehicle) != f->second.vehicles.end());
            if (ok) kept.push_back(k);
          }
          if (kept.empty()) throw ConfigError(spec.path + ": variants.fault: no fault kind enabled for " + vehicle);
          p.dist.texts = kept;
        }
        const int group_start = index;
        for (int g = 0; g < count; ++g, ++index) {
          Scenario s;
          s.cls = cs.name;
          s.variant = variant;
          s.vehicle = vehicle;
          s.index = index;
          // One factor at a time: every value flies the same scenarios (draws and noise seed of the
          // row's position in its block), so only the factor differs between blocks.
          s.seed = ScenarioSeed(spec.seed, spec.factor ? group_start + g % cit->second : index);
          char idbuf[64];
          std::snprintf(idbuf, sizeof idbuf, "%s-%s-%s-%04d", cs.name.c_str(), variant.c_str(), vehicle.c_str(), g);
          s.id = idbuf;
          s.base = cs.base;
          s.vehicle_file = vfile;
          Rng rng(s.seed);
          // Factor campaigns: value j for the j-th block of rows; grids enumerate within the block.
          long grid_rest = spec.factor ? g % cit->second : g;
          std::map<std::string, Drawn> v;
          for (const ParamSpec& p : cs.params) v[p.name] = Draw(p.dist, rng, grid_rest);
          // Variant grids are their own factorial on the same index (fault kinds cycle row by row):
          // after the class grids they would change only every 40-56 rows and miss kinds.
          long variant_rest = spec.factor ? g % cit->second : g;
          for (const ParamSpec& p : vparams) v[p.name] = Draw(p.dist, rng, variant_rest);
          auto num = [&](const std::string& k, double dflt) { return v.count(k) ? v[k].number : dflt; };
          auto set = [&](const std::string& key, const std::string& value) { s.overrides.push_back(key + "=" + value); };
          auto pad = [&](const std::string& name) {
            const auto it = base.pad_index.find(name);
            if (it == base.pad_index.end()) {
              throw ConfigError(cs.base + ": pads: no pad '" + name + "' (the campaign moves it)");
            }
            return "pads." + std::to_string(it->second) + ".r_I_m";
          };
          auto bearing = [](double d_m, double b_deg, double& e, double& n) {
            e = Round6(d_m * std::sin(b_deg * kPi / 180.0));
            n = Round6(d_m * std::cos(b_deg * kPi / 180.0));
          };

          const double climb_m = num("climb_altitude_m", 30.0);
          set("flight_sw.targets.ascent.r_I_m", Vec(climb_m, 0, 0));
          double pad_e = 0, pad_n = 0, pad_d = 0;
          std::string land_pad = cs.name == "1D" ? "takeoff" : "landing";
          if (cs.name != "1D") {
            pad_d = num("pad_distance_m", 100.0);
            bearing(pad_d, num("pad_bearing_deg", 0.0), pad_e, pad_n);
            set(pad("landing"), Vec(0, pad_e, pad_n));
          }
          if (v.count("abort_distance_m")) {
            double e = 0, n = 0;
            bearing(num("abort_distance_m", 30.0), num("abort_bearing_deg", 0.0), e, n);
            set(pad("abort"), Vec(0, e, n));
          }
          const double flight_s = EstimatedFlightS(climb_m, pad_d);
          const double bound_s = FlightLowerBoundS(climb_m, pad_d);
          if (cs.name == "RTG") {
            double e = 0, n = 0;
            const double phase = num("retarget_phase", 0.5);
            const bool late = phase >= kLatePhase && v.count("late_retarget_distance_m") > 0;
            if (late) {
              // Late: a pad near the landing pad (a divert the policy accepts, or a last-seconds replan).
              bearing(num("late_retarget_distance_m", 10.0), num("retarget_bearing_deg", 0.0), e, n);
              e = Round6(pad_e + e);
              n = Round6(pad_n + n);
            } else {
              bearing(num("retarget_distance_m", 50.0), num("retarget_bearing_deg", 0.0), e, n);
            }
            set(pad("retarget"), Vec(0, e, n));
            // Phases of the flight: 0 = liftoff, 1 = the touchdown's lower bound (capped before it).
            set("flight_sw.targets.retargets.0.t_s",
                Num(std::min(kLiftoffS + phase * (bound_s - kLiftoffS), bound_s - (late ? kLateMarginS : kFarMarginS))));
            // A retarget in ascent changes the descent plan's pad and one in landing guidance is a
            // divert (docs/flight_sw.md): no `retarget` plan then; landing on the new pad is the proof.
            set("pass_criteria.min_plans_applied", "2");
            set("pass_criteria.required_plan_reasons", "[first_plan, phase_change]");
            land_pad = "retarget";
            pad_e = e;
            pad_n = n;
          }
          if (v.count("wind_speed_mps")) {
            double e = 0, n = 0;
            bearing(num("wind_speed_mps", 0.0), num("wind_bearing_deg", 0.0), e, n);
            set("environment.wind.steady_I_mps", Vec(0, e, n));
          }
          if (v.count("turbulence_w20_mps")) {
            set("environment.wind.turbulence",
                "{enabled: true, wind_speed_20ft_mps: " + Num(num("turbulence_w20_mps", 0.0)) + "}");
          }
          if (v.count("gust_speed_mps")) {
            double e = 0, n = 0;
            bearing(1.0, num("gust_bearing_deg", 0.0), e, n);
            set("environment.wind.gusts",
                "[{start_s: " + Num(kLiftoffS + num("gust_phase", 0.5) * (flight_s - kLiftoffS)) + ", duration_s: " +
                    Num(num("gust_duration_s", 2.0)) + ", speed_mps: " + Num(num("gust_speed_mps", 10.0)) +
                    ", towards_I: " + Vec(0, e, n) + ", shape: one_minus_cos, ramp_s: 0.3}]");
          }
          std::string infeasible;  // the declaration this row expects, "" for a landing
          if (vs.infeasible.every > 0 && g % vs.infeasible.every == vs.infeasible.every - 1) {
            infeasible = vs.infeasible.kinds[static_cast<std::size_t>(g / vs.infeasible.every) %
                                             vs.infeasible.kinds.size()];
          }
          if (!infeasible.empty()) {
            // A thrust range no flight can use, at any time before the touchdown's bound.
            const double t_s = Round6(num("fault_phase", 0.5) * (bound_s - kLateMarginS));
            const bool low = infeasible == "thrust_below_weight";
            const double tmax = low ? num("thrust_max_weight_fraction", 0.85) * weight_N : thrust_max_N;
            const double tmin = low ? thrust_min_N : num("thrust_min_weight_fraction", 1.2) * weight_N;
            set("faults", "[{type: thrust_range, t_s: " + Num(t_s) + ", thrust_min_N: " + Num(tmin) +
                              ", thrust_max_N: " + Num(tmax) + "}]");
            set("pass_criteria.expect", "declared_infeasible");
            set("pass_criteria.infeasibility", infeasible);
            // The engine runs from ~6 s (start 1 s + 5 s); the monitor confirms over 0.2 s.
            set("pass_criteria.declare_by_s", Num(std::max(t_s, kLiftoffS) + 1.0));
            set("pass_criteria.min_plans_applied", "0");
            set("pass_criteria.required_plan_reasons", "[]");
          } else if (v.count("fault_kind")) {
            const std::string kind = v["fault_kind"].text;
            // Fault times on the touchdown's bound: every fault comes before the touchdown.
            const std::string t = Num(num("fault_phase", 0.5) * bound_s);
            std::string f = "[{type: " + kind + ", t_s: " + t;
            if (kind == "thrust_range") {
              f += ", thrust_min_N: " + Num(num("thrust_min_fraction", 0.3) * thrust_max_N) +
                   ", thrust_max_N: " + Num(num("thrust_max_fraction", 0.8) * thrust_max_N);
            } else if (kind == "thrust_efficiency") {
              f += ", efficiency: " + Num(num("thrust_efficiency", 0.9));
            } else if (kind == "vane_range") {
              f += ", vane_max_deg: " + Num(num("vane_max_deg", 10.0));
            }
            set("faults", f + "}]");
            // A fault may come before the phase change or replace it: only the plans that must be there.
            set("pass_criteria.min_plans_applied", "1");
            set("pass_criteria.required_plan_reasons", "[first_plan]");
          }
          // A landing row of such a variant may instead declare cannot_brake, when the truth certifies it.
          if (vs.allow_cannot_brake && infeasible.empty()) set("pass_criteria.allow_cannot_brake", "true");
          // Truth-model dispersions (the flight software's design model stays nominal).
          for (const DispersionSpec& d : vs.dispersions) {
            if (!d.enabled) continue;
            long no_grid = 0;
            const double offset = d.offset_from.empty() ? 0.0 : YamlNumber(vfile, d.offset_from);
            if (d.axes.empty()) {
              const double x = Round6(offset + Draw(d.dist, rng, no_grid).number);
              set(d.key, Num(x));
              s.dispersed.emplace_back(d.key, x);
            } else {
              double c[3] = {0, 0, 0};
              for (const int a : d.axes) {
                c[a] = Round6(offset + Draw(d.dist, rng, no_grid).number);
                s.dispersed.emplace_back(d.key + "." + std::to_string(a), c[a]);
              }
              set(d.key, Vec(c[0], c[1], c[2]));
            }
          }
          if (spec.factor) {
            const FactorSpec& f = *spec.factor;
            const double offset = f.offset_from.empty() ? 0.0 : YamlNumber(vfile, f.offset_from);
            const double x = Round6(offset + f.values[static_cast<std::size_t>(g / cit->second)]);
            set(f.key, Num(x));
            s.factor = f.name + "=" + Num(x);
            s.dispersed.emplace_back(f.key, x);
          }
          s.expected = infeasible.empty() ? "landing:" + land_pad : "declared_infeasible:" + infeasible;
          const auto en = base.pad_en.find(land_pad);
          if (cs.name == "1D" && en != base.pad_en.end()) {
            pad_e = en->second.first;
            pad_n = en->second.second;
          }
          s.pad_east_m = pad_e;
          s.pad_north_m = pad_n;
          for (const Requirement& r : spec.requirements) s.requirements.push_back(r.id);
          plan.push_back(std::move(s));
        }
      }
    }
  }
  return plan;
}

std::vector<std::string> DispersedNames(const std::vector<Scenario>& plan) {
  std::vector<std::string> names;
  for (const Scenario& s : plan) {
    for (const auto& [name, value] : s.dispersed) {
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  }
  return names;
}

std::vector<Scenario> StratifiedSample(const std::vector<Scenario>& plan, int n) {
  std::map<std::string, std::vector<std::size_t>> groups;  // class/variant/vehicle -> rows
  std::vector<std::string> order;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const std::string g = plan[i].cls + "/" + plan[i].variant + "/" + plan[i].vehicle;
    if (groups.count(g) == 0) order.push_back(g);
    groups[g].push_back(i);
  }
  std::vector<bool> take(plan.size(), false);
  const double fraction = plan.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(plan.size());
  for (const std::string& g : order) {
    const std::vector<std::size_t>& rows = groups[g];
    // Proportional allocation, at least one row per group; evenly spaced within the group.
    const std::size_t k = std::min(rows.size(), std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(
                                                                               fraction * static_cast<double>(rows.size())))));
    for (std::size_t j = 0; j < k; ++j) take[rows[j * rows.size() / k]] = true;
  }
  std::vector<Scenario> out;
  for (std::size_t i = 0; i < plan.size(); ++i) {
    if (take[i]) out.push_back(plan[i]);
  }
  return out;
}

std::vector<Scenario> Shard(const std::vector<Scenario>& rows, int i, int n) {
  std::vector<Scenario> out;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (static_cast<int>(k % static_cast<std::size_t>(n)) == i) out.push_back(rows[k]);
  }
  return out;
}

std::string ShellQuote(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:") ==
                           std::string::npos) {
    return word;
  }
  std::string out = "'";
  for (const char c : word) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string RerunCommand(const Scenario& s, const std::string& out_dir) {
  std::string cmd = "build/bin/fes --mission " + ShellQuote(s.base) + " --vehicle " + ShellQuote(s.vehicle_file);
  for (const std::string& o : s.overrides) cmd += " --set " + ShellQuote(o);
  cmd += " --seed " + std::to_string(s.seed) + " --out " + ShellQuote(out_dir.empty() ? "out/rerun/" + s.id : out_dir);
  return cmd;
}

namespace {
const std::vector<std::string> kManifestColumns = {"id",       "class",        "variant",   "vehicle",
                                                   "index",    "seed",         "base",      "vehicle_file",
                                                   "expected", "requirements", "factor",    "pad_east_m",
                                                   "pad_north_m", "overrides", "rerun"};
std::string Join(const std::vector<std::string>& v, char sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? std::string(1, sep) : "") + v[i];
  return s;
}
std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  std::string cur;
  for (const char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}
}  // namespace

void WriteManifest(const std::string& path, const std::vector<Scenario>& plan) {
  const std::vector<std::string> dnames = DispersedNames(plan);
  std::vector<std::string> header = kManifestColumns;
  for (const std::string& d : dnames) header.push_back("d." + d);
  std::string text = CsvLine(header);
  for (const Scenario& s : plan) {
    // Overrides are joined with a line feed: YAML flow values hold commas and semicolons never
    // appear, but a line feed is unambiguous (the CSV field is quoted).
    std::vector<std::string> f = {s.id, s.cls, s.variant, s.vehicle, std::to_string(s.index), std::to_string(s.seed),
                                  s.base, s.vehicle_file, s.expected, Join(s.requirements, ';'), s.factor,
                                  Num(s.pad_east_m), Num(s.pad_north_m), Join(s.overrides, '\n'), RerunCommand(s)};
    for (const std::string& d : dnames) {
      const auto it = std::find_if(s.dispersed.begin(), s.dispersed.end(), [&](const auto& p) { return p.first == d; });
      f.push_back(it == s.dispersed.end() ? "" : FormatShortest(it->second));
    }
    text += CsvLine(f);
  }
  // Per-process temporary name: shards sharing a folder re-plan it at the same time (campaign-parallel
  // shards lost the manifest to "cannot rename manifest.csv.tmp"); the last rename wins, same content.
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(tmp + ": cannot write");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot rename " + tmp);
}

std::vector<Scenario> ReadManifest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read (run `campaign plan` first)");
  std::stringstream ss;
  ss << in.rdbuf();
  const auto rows = ParseCsv(ss.str(), path);
  if (rows.empty()) throw std::runtime_error(path + ": empty manifest");
  const std::vector<std::string>& h = rows[0];
  if (h.size() < kManifestColumns.size() ||
      !std::equal(kManifestColumns.begin(), kManifestColumns.end(), h.begin())) {
    throw std::runtime_error(path + ":1: not a campaign manifest (unexpected header)");
  }
  std::vector<Scenario> plan;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& f = rows[r];
    if (f.size() != h.size()) {
      throw std::runtime_error(path + ": row " + std::to_string(r + 1) + ": " + std::to_string(f.size()) +
                               " fields, header has " + std::to_string(h.size()));
    }
    Scenario s;
    s.id = f[0];
    s.cls = f[1];
    s.variant = f[2];
    s.vehicle = f[3];
    s.index = std::stoi(f[4]);
    s.seed = std::stoull(f[5]);
    s.base = f[6];
    s.vehicle_file = f[7];
    s.expected = f[8];
    s.requirements = Split(f[9], ';');
    s.factor = f[10];
    s.pad_east_m = std::stod(f[11]);
    s.pad_north_m = std::stod(f[12]);
    s.overrides = Split(f[13], '\n');
    for (std::size_t c = kManifestColumns.size(); c < h.size(); ++c) {
      if (!f[c].empty()) s.dispersed.emplace_back(h[c].substr(2), std::stod(f[c]));
    }
    plan.push_back(std::move(s));
  }
  return plan;
}

}  // namespace fsvf::campaign
