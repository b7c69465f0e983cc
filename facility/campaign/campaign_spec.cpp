#include "facility/campaign/campaign_spec.hpp"

#include <algorithm>
#include <filesystem>

#include "common/config/config_node.hpp"

namespace fsvf::campaign {
namespace {

const std::vector<std::string> kClasses = {"1D", "3D", "RTG"};
const std::vector<std::string> kVariants = {"nominal", "robust", "fault"};
const std::vector<std::string> kVehicles = {"single", "triple"};
const std::vector<std::string> kFaultKinds = {"thrust_range", "thrust_efficiency", "vane_range", "engine_out"};

bool IsTextParam(const std::string& name) { return name == "fault_kind"; }

// A path of the campaign file (relative to it) as the working directory sees it, e.g.
// config/campaigns/bases/1d.yaml: what a printed rerun command names.
std::string Near(const std::string& campaign_path, const std::string& rel) {
  namespace fs = std::filesystem;
  const fs::path p = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(campaign_path).parent_path() / rel;
  return p.lexically_normal().string();
}

Distribution ParseDistribution(ConfigNode& n, bool text) {
  Distribution d;
  int kinds = 0;
  for (const char* k : {"grid", "uniform", "normal", "choice"}) kinds += n.Has(k) ? 1 : 0;
  if (kinds != 1) n.Fail("grid", "give exactly one of grid, uniform, normal, choice");
  if (n.Has("grid") || n.Has("choice")) {
    const std::string key = n.Has("grid") ? "grid" : "choice";
    d.kind = key == "grid" ? Distribution::Kind::kGrid : Distribution::Kind::kChoice;
    if (text) {
      d.texts = n.Strings(key);
    } else {
      d.numbers = n.Numbers(key);
    }
    if (d.Size() == 0) n.Fail(key, "empty list");
  } else if (text) {
    n.Fail(n.Has("uniform") ? "uniform" : "normal", "a text parameter takes grid or choice");
  } else if (n.Has("uniform")) {
    d.kind = Distribution::Kind::kUniform;
    const std::vector<double> v = n.Numbers("uniform");
    if (v.size() != 2 || !(v[0] <= v[1])) n.Fail("uniform", "expected [lo, hi] with lo <= hi");
    d.lo = v[0];
    d.hi = v[1];
  } else {
    d.kind = Distribution::Kind::kNormal;
    ConfigNode nn = n.Child("normal");
    d.mean = nn.Number("mean");
    d.sigma3 = nn.Number("sigma3", Range::NonNegative());
    nn.Finish();
    const std::vector<double> b = n.Numbers("bounds");
    if (b.size() != 2 || !(b[0] <= d.mean && d.mean <= b[1])) {
      n.Fail("bounds", "expected [lo, hi] with lo <= mean <= hi (a bounded normal)");
    }
    d.lo = b[0];
    d.hi = b[1];
  }
  return d;
}

std::vector<ParamSpec> ParseParams(ConfigNode& n, const std::vector<std::string>& known) {
  std::vector<ParamSpec> out;
  for (const std::string& name : known) {
    if (!n.Has(name)) continue;
    ConfigNode p = n.Child(name);
    out.push_back({name, ParseDistribution(p, IsTextParam(name))});
    p.Finish();
  }
  n.Finish();  // an unknown parameter name is an error naming it
  return out;
}

}  // namespace

const std::vector<std::string>& KnownClassParams() {
  static const std::vector<std::string> k = {"climb_altitude_m",     "pad_bearing_deg",     "pad_distance_m",
                                             "retarget_phase",       "retarget_distance_m", "retarget_bearing_deg",
                                             "abort_distance_m",     "abort_bearing_deg",   "late_retarget_phase",
                                             "late_retarget_distance_m"};
  return k;
}

const std::vector<std::string>& KnownVariantParams() {
  static const std::vector<std::string> k = {
      "wind_speed_mps", "wind_bearing_deg",     "turbulence_w20_mps",  "gust_speed_mps",
      "gust_bearing_deg", "gust_phase",         "gust_duration_s",     "fault_kind",
      "fault_phase",    "thrust_max_fraction", "thrust_min_fraction", "thrust_efficiency",
      "vane_max_deg",   "thrust_max_weight_fraction", "thrust_min_weight_fraction"};
  return k;
}

const std::vector<std::string>& KnownCriteria() {
  static const std::vector<std::string> k = {"landing_error", "touchdown_pad", "touchdown_vz", "tilt",
                                             "rate",          "plans",         "outcome",       "cannot_brake"};
  return k;
}

CampaignSpec LoadCampaign(const std::string& path) {
  CampaignSpec s;
  s.path = path;
  ConfigNode root = ConfigNode::LoadFile(path);
  s.name = root.String("name");
  s.seed = static_cast<std::uint64_t>(root.Integer("seed", Range::Between(0, 2.0e9)));
  s.timeout_s = root.Number("timeout_s", 60.0, Range{0.0, 3600.0, true, false});
  {
    ConfigNode v = root.Child("vehicles");
    for (const std::string& name : kVehicles) {
      if (v.Has(name)) s.vehicles[name] = Near(path, v.String(name));
    }
    v.Finish();
    if (s.vehicles.empty()) root.Fail("vehicles", "at least one of single, triple");
  }
  for (ConfigNode& r : root.List("requirements", true)) {
    Requirement q;
    q.id = r.String("id");
    q.criterion = r.Choice("criterion", KnownCriteria());
    q.text = r.String("text");
    r.Finish();
    for (const Requirement& other : s.requirements) {
      if (other.id == q.id) r.Fail("id", "duplicate requirement id " + q.id);
    }
    s.requirements.push_back(q);
  }
  for (ConfigNode& c : root.List("classes", true)) {
    ClassSpec cs;
    cs.name = c.Choice("class", kClasses);
    for (const ClassSpec& other : s.classes) {
      if (other.name == cs.name) c.Fail("class", "class listed twice");
    }
    cs.base = Near(path, c.String("base"));
    if (!std::filesystem::exists(cs.base)) c.Fail("base", "no such file: " + cs.base);
    ConfigNode counts = c.Child("counts");
    for (const std::string& variant : kVariants) {
      if (!counts.Has(variant)) continue;
      ConfigNode per = counts.Child(variant);
      for (const std::string& vehicle : kVehicles) {
        if (!per.Has(vehicle)) continue;
        if (s.vehicles.count(vehicle) == 0) per.Fail(vehicle, "no such vehicle in vehicles:");
        cs.counts[variant][vehicle] = per.Integer(vehicle, Range::Between(0, 1e6));
      }
      per.Finish();
    }
    counts.Finish();
    if (auto p = c.OptionalChild("params")) cs.params = ParseParams(*p, KnownClassParams());
    c.Finish();
    s.classes.push_back(cs);
  }
  ConfigNode variants = root.Child("variants");
  for (const std::string& name : kVariants) {
    if (!variants.Has(name)) continue;
    ConfigNode v = variants.Child(name);
    VariantSpec vs;
    vs.name = name;
    if (auto p = v.OptionalChild("params")) vs.params = ParseParams(*p, KnownVariantParams());
    for (ConfigNode& d : v.List("dispersions")) {
      DispersionSpec ds;
      ds.key = d.String("key");
      ds.offset_from = d.String("offset_from", "");
      if (d.Has("axes")) {
        for (const double a : d.Numbers("axes", Range::Between(0, 2))) ds.axes.push_back(static_cast<int>(a));
      }
      ds.enabled = d.Bool("enabled", true);
      ds.dist = ParseDistribution(d, false);
      d.Finish();
      vs.dispersions.push_back(ds);
    }
    if (auto fk = v.OptionalChild("fault_kinds")) {
      for (const std::string& kind : kFaultKinds) {
        if (!fk->Has(kind)) continue;
        ConfigNode k = fk->Child(kind);
        FaultKindSpec f;
        f.vehicles = k.Strings("vehicles", kVehicles);
        f.enabled = k.Bool("enabled", true);
        k.Finish();
        vs.fault_kinds[kind] = f;
      }
      fk->Finish();
    }
    if (auto inf = v.OptionalChild("infeasible")) {
      vs.infeasible.every = static_cast<int>(inf->Integer("every", Range::Between(2, 1e6)));
      vs.infeasible.kinds = inf->Strings("kinds", {"thrust_below_weight", "min_thrust_above_weight"});
      if (vs.infeasible.kinds.empty()) inf->Fail("kinds", "empty list");
      inf->Finish();
    }
    if (auto lc = v.OptionalChild("landing_criteria")) {
      vs.allow_cannot_brake = lc->Bool("allow_cannot_brake", false);
      lc->Finish();
    }
    v.Finish();
    s.variants.push_back(vs);
  }
  variants.Finish();
  for (const ClassSpec& c : s.classes) {
    for (const auto& count : c.counts) {
      const std::string& variant = count.first;  // a named reference: lambdas cannot capture bindings (C++17)
      const bool defined = std::any_of(s.variants.begin(), s.variants.end(),
                                       [&](const VariantSpec& v) { return v.name == variant; });
      if (!defined) root.Fail("variants", "class " + c.name + " counts variant " + variant + ", not defined here");
    }
  }
  if (auto f = root.OptionalChild("factor")) {
    FactorSpec fs;
    fs.name = f->String("name");
    fs.key = f->String("key");
    fs.values = f->Numbers("values");
    if (fs.values.empty()) f->Fail("values", "empty list");
    fs.offset_from = f->String("offset_from", "");
    f->Finish();
    s.factor = fs;
  }
  root.Finish();
  return s;
}

}  // namespace fsvf::campaign
