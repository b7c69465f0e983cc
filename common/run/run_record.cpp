#include "common/run/run_record.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace fsvf::run {
namespace {

using nlohmann::json;

template <typename T>
json Opt(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

json Vec(const Vec3& v) { return json::array({v[0], v[1], v[2]}); }

/// Reads a record field with a message naming the file and the key.
class Reader {
 public:
  Reader(const json& j, std::string what, std::string path = "")
      : j_(j), what_(std::move(what)), path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& reason) const {
    throw std::runtime_error(what_ + ": " + Key(key) + ": " + reason);
  }
  [[nodiscard]] const json& At(const std::string& key) const {
    if (!j_.is_object()) Fail(key, "parent is not an object");
    const auto it = j_.find(key);
    if (it == j_.end()) Fail(key, "missing");
    return *it;
  }
  [[nodiscard]] bool IsNull(const std::string& key) const { return At(key).is_null(); }
  template <typename T>
  [[nodiscard]] T Get(const std::string& key) const {
    try {
      return At(key).get<T>();
    } catch (const json::exception& e) {
      Fail(key, std::string("wrong type (") + e.what() + ")");
    }
  }
  template <typename T>
  [[nodiscard]] std::optional<T> GetOpt(const std::string& key) const {
    if (IsNull(key)) return std::nullopt;
    return Get<T>(key);
  }
  template <typename T>
  [[nodiscard]] std::optional<T> GetOptIfPresent(const std::string& key) const {
    if (!j_.is_object() || j_.find(key) == j_.end()) return std::nullopt;
    return GetOpt<T>(key);
  }
  [[nodiscard]] Vec3 Vector(const std::string& key) const {
    const auto v = Get<std::vector<double>>(key);
    if (v.size() != 3) Fail(key, "expected 3 numbers");
    return {v[0], v[1], v[2]};
  }
  [[nodiscard]] Reader Child(const std::string& key) const { return {At(key), what_, Key(key)}; }

 private:
  [[nodiscard]] std::string Key(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  const json& j_;
  std::string what_;
  std::string path_;
};

json ToJson(const TouchdownFacts& t) {
  return {{"t_s", t.t_s},
          {"r_I_m", Vec(t.r_I_m)},
          {"v_I_mps", Vec(t.v_I_mps)},
          {"vertical_speed_mps", t.vertical_speed_mps},
          {"tilt_deg", t.tilt_deg},
          {"rate_norm_dps", t.rate_norm_dps},
          {"mass_kg", t.mass_kg}};
}

TouchdownFacts TouchdownFromJson(const Reader& r) {
  TouchdownFacts t;
  t.t_s = r.Get<double>("t_s");
  t.r_I_m = r.Vector("r_I_m");
  t.v_I_mps = r.Vector("v_I_mps");
  t.vertical_speed_mps = r.Get<double>("vertical_speed_mps");
  t.tilt_deg = r.Get<double>("tilt_deg");
  t.rate_norm_dps = r.Get<double>("rate_norm_dps");
  t.mass_kg = r.Get<double>("mass_kg");
  return t;
}

json ToJson(const BrakingBoundFacts& b) {
  return {{"t_fault_s", b.t_fault_s},
          {"fault_kind", b.fault_kind},
          {"height_m", b.height_m},
          {"v_up_mps", b.v_up_mps},
          {"mass_kg", b.mass_kg},
          {"thrust_N", b.thrust_N},
          {"thrust_max_N", b.thrust_max_N},
          {"weight_N", b.weight_N},
          {"soft_speed_mps", b.soft_speed_mps},
          {"min_touchdown_speed_mps", Opt(b.min_touchdown_speed_mps)},
          {"soft_at_height_m", Opt(b.soft_at_height_m)},
          {"capped", b.capped}};
}

json ToJson(const std::optional<BrakingBoundFacts>& b) { return b ? ToJson(*b) : json(nullptr); }

/// Absent (records written before the key) or null: nullopt.
std::optional<BrakingBoundFacts> BrakingBoundFromJson(const Reader& parent) {
  if (!parent.GetOptIfPresent<json>("braking_bound")) return std::nullopt;
  const Reader r = parent.Child("braking_bound");
  BrakingBoundFacts b;
  b.t_fault_s = r.Get<double>("t_fault_s");
  b.fault_kind = r.Get<std::string>("fault_kind");
  b.height_m = r.Get<double>("height_m");
  b.v_up_mps = r.Get<double>("v_up_mps");
  b.mass_kg = r.Get<double>("mass_kg");
  b.thrust_N = r.Get<double>("thrust_N");
  b.thrust_max_N = r.Get<double>("thrust_max_N");
  b.weight_N = r.Get<double>("weight_N");
  b.soft_speed_mps = r.Get<double>("soft_speed_mps");
  b.min_touchdown_speed_mps = r.GetOpt<double>("min_touchdown_speed_mps");
  b.soft_at_height_m = r.GetOpt<double>("soft_at_height_m");
  b.capped = r.Get<bool>("capped");
  return b;
}

json ToJson(const SimFacts& s) {
  return {{"touchdown", s.touchdown ? ToJson(*s.touchdown) : json(nullptr)},
          {"braking_bound", ToJson(s.braking_bound)},
          {"ever_airborne", s.ever_airborne},
          {"max_altitude_m", s.max_altitude_m},
          {"initial_mass_kg", s.initial_mass_kg},
          {"final_mass_kg", s.final_mass_kg},
          {"fuel_used_kg", s.FuelUsedKg()}};
}

SimFacts SimFactsFromJson(const Reader& r) {
  SimFacts s;
  if (!r.IsNull("touchdown")) s.touchdown = TouchdownFromJson(r.Child("touchdown"));
  s.braking_bound = BrakingBoundFromJson(r);
  s.ever_airborne = r.Get<bool>("ever_airborne");
  s.max_altitude_m = r.Get<double>("max_altitude_m");
  s.initial_mass_kg = r.Get<double>("initial_mass_kg");
  s.final_mass_kg = r.Get<double>("final_mass_kg");
  return s;
}

json ToJson(const FswFacts& f) {
  json plans = json::array();
  for (const PlanOutcome& p : f.plans) {
    plans.push_back({{"id", p.id}, {"t_s", p.t_s}, {"applied", p.applied}, {"what", p.what},
                     {"reason", p.reason}, {"solve_ms", p.solve_ms}, {"iterations", p.iterations}});
  }
  return {{"mode_sequence", f.mode_sequence}, {"final_mode", f.final_mode},
          {"emergency", f.emergency},         {"plans_applied", f.PlansApplied()},
          {"min_error_used", f.MinErrorUsed()}, {"plans", plans},
          {"declared_infeasibility", Opt(f.declared_infeasibility)},
          {"declared_at_s", Opt(f.declared_at_s)},
          {"safe_action", Opt(f.safe_action)},
          {"retargets_accepted", f.retargets_accepted},
          {"retargets_rejected", f.retargets_rejected}};
}

FswFacts FswFactsFromJson(const Reader& r) {
  FswFacts f;
  f.mode_sequence = r.Get<std::vector<int>>("mode_sequence");
  f.final_mode = r.Get<int>("final_mode");
  f.emergency = r.Get<bool>("emergency");
  // Added keys: a record written before them has none (absent = not declared).
  f.declared_infeasibility = r.GetOptIfPresent<std::string>("declared_infeasibility");
  f.declared_at_s = r.GetOptIfPresent<double>("declared_at_s");
  f.safe_action = r.GetOptIfPresent<std::string>("safe_action");
  f.retargets_accepted = r.GetOptIfPresent<int>("retargets_accepted").value_or(0);
  f.retargets_rejected = r.GetOptIfPresent<int>("retargets_rejected").value_or(0);
  const json& plans = r.At("plans");
  if (!plans.is_array()) r.Fail("plans", "expected an array");
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const Reader p(plans[i], "", "plans[" + std::to_string(i) + "]");
    PlanOutcome o;
    try {
      o.id = p.Get<std::uint32_t>("id");
      o.t_s = p.Get<double>("t_s");
      o.applied = p.Get<bool>("applied");
      o.what = p.Get<std::string>("what");
      o.reason = p.Get<std::string>("reason");
      o.solve_ms = p.Get<double>("solve_ms");
      o.iterations = p.Get<int>("iterations");
    } catch (const std::runtime_error& e) {
      r.Fail("plans", std::string(e.what()).substr(2));  // ": plans[i].key: reason" -> named by r
    }
    f.plans.push_back(o);
  }
  return f;
}

}  // namespace

Provenance MakeProvenance(const std::string& mission_file, const std::string& vehicle_file,
                          std::uint64_t seed, std::vector<std::string> overrides) {
  Provenance p;
  p.git_revision = FSVF_GIT_REVISION;
  p.version = FSVF_VERSION;
  p.mission_file = mission_file;
  p.vehicle_file = vehicle_file;
  p.seed = seed;
  p.overrides = std::move(overrides);
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a over the inputs as given
  auto add = [&h](const std::string& bytes) {
    for (const char c : bytes) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ULL;
    h = (h ^ 0xffU) * 0x100000001b3ULL;  // separator: "ab"+"c" differs from "a"+"bc"
  };
  for (const std::string& f : {mission_file, vehicle_file}) {
    std::ifstream in(f, std::ios::binary);
    if (!in) throw std::runtime_error(f + ": cannot open");
    add(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
  }
  for (const std::string& o : p.overrides) add(o);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  p.config_digest = hex;
  return p;
}

std::vector<std::string> OverrideOrigins(const std::vector<ConfigOverride>& overrides) {
  std::vector<std::string> out;
  out.reserve(overrides.size());
  for (const ConfigOverride& o : overrides) out.push_back(o.origin);
  return out;
}

const char* RunKindLabel(RunKind k) {
  switch (k) {
    case RunKind::kFes: return "FES";
    case RunKind::kSvfLockstep: return "SVF lockstep";
    case RunKind::kSvfRealtime: return "SVF real time";
    case RunKind::kOpenLoop: return "open loop";
  }
  return "?";
}

int FswFacts::PlansApplied() const {
  int n = 0;
  for (const auto& p : plans) n += p.applied ? 1 : 0;
  return n;
}

std::vector<std::string> FswFacts::AppliedReasons() const {
  std::vector<std::string> r;
  for (const auto& p : plans) {
    if (p.applied) r.push_back(p.reason);
  }
  return r;
}

bool FswFacts::MinErrorUsed() const {
  for (const auto& p : plans) {
    if (p.applied && p.what == "min_landing_error") return true;
  }
  return false;
}

std::string VerdictText(const RunRecord& r) {
  if (!r.valid) return "INVALID: " + r.invalid_reason;
  if (!r.verdict) return "no verdict";
  return r.verdict->pass ? "PASS" : "FAIL";
}

std::string OutcomeText(const RunRecord& r) {
  if (!r.valid) return "INVALID: " + r.invalid_reason;  // the same word as VerdictText
  if (!r.verdict) return "no verdict";
  if (r.verdict->pass) {
    if (r.verdict->declared_infeasibility) {
      return "infeasible, declared and handled: " + *r.verdict->declared_infeasibility;
    }
    return "pass";
  }
  std::string s = "fail: ";
  for (std::size_t i = 0; i < r.verdict->failures.size(); ++i) {
    s += (i ? "; " : "") + r.verdict->failures[i];
  }
  return s;
}

int ExitCode(const RunRecord& r) {
  if (!r.valid) return 3;
  if (r.verdict && !r.verdict->pass) return 1;
  return 0;
}

nlohmann::json ToJson(const RunRecord& r) {
  const Provenance& p = r.provenance;
  json j;
  j["run_kind"] = RunKindLabel(r.kind);
  j["producer"] = r.producer;
  j["run_id"] = Opt(r.run_id);
  j["mission"] = r.mission;
  j["expected_outcome"] = r.expected_outcome;
  j["valid"] = r.valid;
  j["invalid_reason"] = r.valid ? json(nullptr) : json(r.invalid_reason);
  j["invalid_kind"] = (r.valid || !r.invalid_kind) ? json(nullptr) : json(std::string(InvalidKindName(*r.invalid_kind)));
  j["pass"] = (r.verdict && r.valid) ? json(r.verdict->pass) : json(nullptr);
  j["verdict"] = VerdictText(r);
  j["outcome"] = OutcomeText(r);
  j["failures"] = r.verdict ? json(r.verdict->failures) : json(nullptr);
  j["criteria"] = r.criteria;
  // The judged facts, flat (a campaign row is this record flattened); null where they do not exist.
  const FlightFacts none;
  const FlightFacts& f = r.facts ? *r.facts : none;
  const bool have = r.facts.has_value();
  auto fact = [&](const json& v) { return have ? v : json(nullptr); };
  j["touched_down"] = fact(f.touched_down);
  j["touchdown_pad"] = fact(Opt(f.touchdown_pad));
  j["landing_error_m"] = fact(Opt(f.landing_error_m));
  j["touchdown_vz_mps"] = fact(Opt(f.touchdown_vz_mps));
  j["tilt_deg"] = fact(Opt(f.tilt_deg));
  j["rate_norm_dps"] = fact(Opt(f.rate_norm_dps));
  j["fuel_used_kg"] = fact(Opt(f.fuel_used_kg));
  j["max_altitude_m"] = fact(f.max_altitude_m);
  j["plans_applied"] = fact(f.plans_applied);
  j["plan_reasons"] = fact(f.plan_reasons);
  j["min_error_used"] = fact(f.min_error_used);
  j["emergency"] = fact(f.emergency);
  j["final_mode"] = fact(f.final_mode);
  j["touchdown_t_s"] = fact(Opt(f.touchdown_t_s));
  j["declared_infeasibility"] = fact(Opt(f.declared_infeasibility));
  j["declared_at_s"] = fact(Opt(f.declared_at_s));
  j["safe_action"] = fact(Opt(f.safe_action));
  j["braking_bound"] = fact(ToJson(f.braking_bound));
  j["sim"] = r.sim ? ToJson(*r.sim) : json(nullptr);
  j["flight"] = r.fsw ? ToJson(*r.fsw) : json(nullptr);
  j["command_digest"] = Opt(r.command_digest);
  j["commands"] = Opt(r.commands);
  j["sim_time_s"] = Opt(r.sim_time_s);
  j["wall_time_s"] = Opt(r.wall_time_s);
  j["realtime_factor"] = Opt(r.realtime_factor);
  if (r.link_health) {
    const LinkHealth& h = *r.link_health;
    j["link_health"] = {{"commands_applied", Opt(h.commands_applied)},
                        {"commands_late", Opt(h.commands_late)},
                        {"commands_stale", Opt(h.commands_stale)},
                        {"periods_held", Opt(h.periods_held)},
                        {"command_age_p50_periods", Opt(h.command_age_p50_periods)},
                        {"command_age_p99_periods", Opt(h.command_age_p99_periods)},
                        {"command_age_max_periods", Opt(h.command_age_max_periods)},
                        {"command_in_effect_max_age_periods", Opt(h.command_in_effect_max_age_periods)},
                        {"max_wakeup_lateness_ms", Opt(h.max_wakeup_lateness_ms)},
                        {"frame_loss_fraction", Opt(h.frame_loss_fraction)},
                        {"frames_superseded", h.frames_superseded},
                        {"commands_old", Opt(h.commands_old)},
                        {"periods_held_old", Opt(h.periods_held_old)},
                        {"periods_held_old_fraction", Opt(h.periods_held_old_fraction)},
                        {"periods_held_old_max_window", Opt(h.periods_held_old_max_window)},
                        {"frames_late", Opt(h.frames_late)},
                        {"frames_duplicate", Opt(h.frames_duplicate)},
                        {"frames_implausible", Opt(h.frames_implausible)}};
  } else {
    j["link_health"] = nullptr;
  }
  j["provenance"] = {{"git_revision", p.git_revision}, {"version", p.version},
                     {"mission_file", p.mission_file}, {"vehicle_file", p.vehicle_file},
                     {"seed", p.seed},                 {"overrides", p.overrides},
                     {"config_digest", p.config_digest}};
  j["details"] = r.details;
  return j;
}

RunRecord RunRecordFromJson(const nlohmann::json& j, const std::string& what) {
  const Reader rd(j, what);
  RunRecord r;
  const std::string kind = rd.Get<std::string>("run_kind");
  bool known = false;
  for (const RunKind k : {RunKind::kFes, RunKind::kSvfLockstep, RunKind::kSvfRealtime, RunKind::kOpenLoop}) {
    if (kind == RunKindLabel(k)) {
      r.kind = k;
      known = true;
    }
  }
  if (!known) rd.Fail("run_kind", "unknown run kind '" + kind + "'");
  r.producer = rd.Get<std::string>("producer");
  r.run_id = rd.GetOptIfPresent<std::string>("run_id");  // absent in records written before it existed
  r.mission = rd.Get<std::string>("mission");
  r.expected_outcome = rd.Get<std::string>("expected_outcome");
  r.valid = rd.Get<bool>("valid");
  if (!r.valid) r.invalid_reason = rd.Get<std::string>("invalid_reason");
  // Absent in records written before the key existed: read as null.
  if (const auto ik = rd.GetOptIfPresent<std::string>("invalid_kind"); ik && !r.valid) {
    r.invalid_kind = InvalidKindFromName(*ik);
    if (!r.invalid_kind) rd.Fail("invalid_kind", "unknown kind '" + *ik + "'");
  }
  if (!rd.IsNull("failures")) {
    Verdict v;
    v.failures = rd.Get<std::vector<std::string>>("failures");
    v.pass = rd.IsNull("pass") ? v.failures.empty() : rd.Get<bool>("pass");
    const std::string outcome = rd.GetOptIfPresent<std::string>("outcome").value_or("");
    const std::string declared = "infeasible, declared and handled: ";
    if (v.pass && outcome.rfind(declared, 0) == 0) v.declared_infeasibility = outcome.substr(declared.size());
    r.verdict = v;
  }
  r.criteria = rd.At("criteria");
  if (!rd.IsNull("touched_down")) {
    FlightFacts f;
    f.touched_down = rd.Get<bool>("touched_down");
    f.touchdown_pad = rd.GetOpt<std::string>("touchdown_pad");
    f.landing_error_m = rd.GetOpt<double>("landing_error_m");
    f.touchdown_vz_mps = rd.GetOpt<double>("touchdown_vz_mps");
    f.tilt_deg = rd.GetOpt<double>("tilt_deg");
    f.rate_norm_dps = rd.GetOpt<double>("rate_norm_dps");
    f.fuel_used_kg = rd.GetOpt<double>("fuel_used_kg");
    f.max_altitude_m = rd.Get<double>("max_altitude_m");
    f.plans_applied = rd.Get<int>("plans_applied");
    f.plan_reasons = rd.Get<std::vector<std::string>>("plan_reasons");
    f.min_error_used = rd.Get<bool>("min_error_used");
    f.emergency = rd.Get<bool>("emergency");
    f.final_mode = rd.Get<int>("final_mode");
    f.touchdown_t_s = rd.GetOptIfPresent<double>("touchdown_t_s");
    f.declared_infeasibility = rd.GetOptIfPresent<std::string>("declared_infeasibility");
    f.declared_at_s = rd.GetOptIfPresent<double>("declared_at_s");
    f.safe_action = rd.GetOptIfPresent<std::string>("safe_action");
    f.braking_bound = BrakingBoundFromJson(rd);
    r.facts = f;
  }
  if (!rd.IsNull("sim")) r.sim = SimFactsFromJson(rd.Child("sim"));
  if (!rd.IsNull("flight")) r.fsw = FswFactsFromJson(rd.Child("flight"));
  r.command_digest = rd.GetOpt<std::string>("command_digest");
  r.commands = rd.GetOpt<std::uint64_t>("commands");
  r.sim_time_s = rd.GetOpt<double>("sim_time_s");
  r.wall_time_s = rd.GetOpt<double>("wall_time_s");
  r.realtime_factor = rd.GetOpt<double>("realtime_factor");
  // Absent in records written before the key existed: read as null.
  if (j.is_object() && j.contains("link_health") && !j["link_health"].is_null()) {
    const Reader h = rd.Child("link_health");
    LinkHealth l;
    l.commands_applied = h.GetOpt<std::uint64_t>("commands_applied");
    l.commands_late = h.GetOpt<std::uint64_t>("commands_late");
    l.commands_stale = h.GetOpt<std::uint64_t>("commands_stale");
    l.periods_held = h.GetOpt<std::uint64_t>("periods_held");
    l.command_age_p50_periods = h.GetOpt<double>("command_age_p50_periods");
    l.command_age_p99_periods = h.GetOpt<double>("command_age_p99_periods");
    l.command_age_max_periods = h.GetOpt<double>("command_age_max_periods");
    l.command_in_effect_max_age_periods = h.GetOpt<double>("command_in_effect_max_age_periods");
    l.max_wakeup_lateness_ms = h.GetOpt<double>("max_wakeup_lateness_ms");
    l.frame_loss_fraction = h.GetOpt<double>("frame_loss_fraction");
    l.frames_superseded = h.Get<std::uint64_t>("frames_superseded");
    l.commands_old = h.GetOptIfPresent<std::uint64_t>("commands_old");
    l.periods_held_old = h.GetOptIfPresent<std::uint64_t>("periods_held_old");
    l.periods_held_old_fraction = h.GetOptIfPresent<double>("periods_held_old_fraction");
    l.periods_held_old_max_window = h.GetOptIfPresent<std::uint64_t>("periods_held_old_max_window");
    l.frames_late = h.GetOptIfPresent<std::uint64_t>("frames_late");
    l.frames_duplicate = h.GetOptIfPresent<std::uint64_t>("frames_duplicate");
    l.frames_implausible = h.GetOptIfPresent<std::uint64_t>("frames_implausible");
    r.link_health = l;
  }
  const Reader p = rd.Child("provenance");
  r.provenance.git_revision = p.Get<std::string>("git_revision");
  r.provenance.version = p.Get<std::string>("version");
  r.provenance.mission_file = p.Get<std::string>("mission_file");
  r.provenance.vehicle_file = p.Get<std::string>("vehicle_file");
  r.provenance.seed = p.Get<std::uint64_t>("seed");
  r.provenance.overrides = p.Get<std::vector<std::string>>("overrides");
  r.provenance.config_digest = p.Get<std::string>("config_digest");
  r.details = rd.At("details");
  return r;
}

void WriteTextFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << text;
  out.flush();
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

void WriteSummary(const std::filesystem::path& dir, const RunRecord& r) {
  // Written beside and renamed over: a process killed while writing leaves no summary.json or a whole
  // one, never half of one (svf_verdict reads a missing record as a process that died).
  const std::filesystem::path tmp = dir / "summary.json.tmp";
  WriteTextFile(tmp, ToJson(r).dump(2) + "\n");
  std::error_code ec;
  std::filesystem::rename(tmp, dir / "summary.json", ec);
  if (ec) throw std::runtime_error((dir / "summary.json").string() + ": " + ec.message());
}

RunRecord ReadSummary(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(file.string() + ": not JSON (" + e.what() + ")");
  }
  return RunRecordFromJson(j, file.string());
}

}  // namespace fsvf::run
