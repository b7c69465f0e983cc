#include "facility/campaign/result.hpp"

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "facility/campaign/stats.hpp"
#include "flight_sw/mvm/mode_selector.hpp"

namespace fsvf::campaign {
namespace {

template <typename T>
nlohmann::json Opt(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

std::string Join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

nlohmann::json Base(const Scenario& s, double wall_s, const std::string& facility) {
  return {{"id", s.id}, {"index", s.index}, {"seed", s.seed}, {"facility", facility}, {"wall_s", wall_s}};
}

}  // namespace

nlohmann::json FlownResult(const Scenario& s, const facility::FesResult& r, double wall_s,
                           const std::string& facility) {
  nlohmann::json j = Base(s, wall_s, facility);
  const run::RunRecord& rec = r.record;
  const bool pass = rec.verdict && rec.verdict->pass;
  j["status"] = !rec.valid ? "errored" : (pass ? "passed" : "failed");
  j["verdict"] = rec.verdict ? (pass ? "pass" : "fail") : nlohmann::json(nullptr);
  std::vector<std::string> reasons = rec.verdict ? rec.verdict->failures : std::vector<std::string>{};
  if (!rec.valid) reasons.insert(reasons.begin(), rec.invalid_reason);
  j["reason"] = Join(reasons, "; ");
  j["failures"] = reasons;
  // The limits the row was judged against (the report draws them on its distributions).
  nlohmann::json limits = nlohmann::json::object();
  if (rec.criteria.is_object()) {
    for (const char* k : {"landing_error_max_m", "touchdown_vz_mps", "touchdown_vz_tol_mps", "tilt_max_deg",
                          "rate_norm_max_dps"}) {
      if (rec.criteria.contains(k)) limits[k] = rec.criteria[k];
    }
  }
  j["limits"] = limits;
  nlohmann::json m;
  const run::FlightFacts* f = rec.facts ? &*rec.facts : nullptr;
  m["landing_error_m"] = f ? Opt(f->landing_error_m) : nullptr;
  m["touchdown_vz_mps"] = f ? Opt(f->touchdown_vz_mps) : nullptr;
  m["tilt_deg"] = f ? Opt(f->tilt_deg) : nullptr;
  m["rate_norm_dps"] = f ? Opt(f->rate_norm_dps) : nullptr;
  m["fuel_used_kg"] = f ? Opt(f->fuel_used_kg) : nullptr;
  const bool td = rec.sim && rec.sim->touchdown;
  m["flight_time_s"] = td ? nlohmann::json(rec.sim->touchdown->t_s) : nlohmann::json(nullptr);
  m["touchdown_r_east_m"] = td ? nlohmann::json(rec.sim->touchdown->r_I_m.y()) : nlohmann::json(nullptr);
  m["touchdown_r_north_m"] = td ? nlohmann::json(rec.sim->touchdown->r_I_m.z()) : nlohmann::json(nullptr);
  m["plans_applied"] = f ? nlohmann::json(f->plans_applied) : nlohmann::json(nullptr);
  m["emergency"] = f ? nlohmann::json(f->emergency ? 1 : 0) : nlohmann::json(nullptr);
  m["min_error"] = f ? nlohmann::json(f->min_error_used ? 1 : 0) : nlohmann::json(nullptr);
  // The flight software's declared infeasibility (summary.json `declared_infeasibility`), null if none.
  m["infeasibility"] = rec.fsw ? Opt(rec.fsw->declared_infeasibility) : nlohmann::json(nullptr);
  m["command_digest"] = Opt(rec.command_digest);
  // The truth's braking certificate of the first propulsion fault in flight (null: no such fault;
  // braking_bound_mps null with a fault: ideal braking still reaches the soft speed, at braking_soft_at_m).
  const run::BrakingBoundFacts* b = rec.sim && rec.sim->braking_bound ? &*rec.sim->braking_bound : nullptr;
  m["fault_t_s"] = b ? nlohmann::json(b->t_fault_s) : nlohmann::json(nullptr);
  m["fault_h_m"] = b ? nlohmann::json(b->height_m) : nlohmann::json(nullptr);
  m["fault_v_up_mps"] = b ? nlohmann::json(b->v_up_mps) : nlohmann::json(nullptr);
  m["fault_twr"] = b ? nlohmann::json(b->thrust_max_N / b->weight_N) : nlohmann::json(nullptr);
  m["braking_bound_mps"] = b ? Opt(b->min_touchdown_speed_mps) : nlohmann::json(nullptr);
  m["braking_soft_at_m"] = b ? Opt(b->soft_at_height_m) : nlohmann::json(nullptr);
  std::vector<double> it, ms;
  nlohmann::json solves = nlohmann::json::array();
  std::vector<std::string> reasons_requested;
  for (std::size_t i = 0; i < r.solves.size(); ++i) {
    const fsw::PlanRecord& p = r.solves[i];
    it.push_back(p.iterations);
    ms.push_back(p.solve_ms);
    reasons_requested.push_back(p.reason);
    solves.push_back({{"index", i}, {"reason", p.reason}, {"kind", p.kind}, {"status", p.status},
                      {"iterations", p.iterations}, {"solve_ms", p.solve_ms}});
  }
  const Stats si = Describe(it), sm = Describe(ms);
  const bool any = !r.solves.empty();
  m["solves"] = r.solves.size();
  m["iterations_median"] = any ? nlohmann::json(si.median) : nlohmann::json(nullptr);
  m["iterations_max"] = any ? nlohmann::json(si.max) : nlohmann::json(nullptr);
  m["solve_ms_median"] = any ? nlohmann::json(sm.median) : nlohmann::json(nullptr);
  m["solve_ms_mean"] = any ? nlohmann::json(sm.mean) : nlohmann::json(nullptr);
  m["solve_ms_max"] = any ? nlohmann::json(sm.max) : nlohmann::json(nullptr);
  m["solve_ms_min"] = any ? nlohmann::json(sm.min) : nlohmann::json(nullptr);
  m["replan_reasons"] = Join(reasons_requested, ";");
  std::vector<std::string> modes, transitions;
  if (rec.fsw) {
    for (std::size_t i = 0; i < rec.fsw->mode_sequence.size(); ++i) {
      modes.emplace_back(mvm::ModeName(static_cast<mvm::Mode>(rec.fsw->mode_sequence[i])));
      if (i > 0) transitions.push_back(modes[i - 1] + "->" + modes[i]);
    }
  }
  m["modes"] = Join(modes, ";");
  j["metrics"] = m;
  // Where a row's time goes (RunFes's split, wall clock; cpu = the flight's thread CPU time).
  j["cost_s"] = {{"cpu", r.cpu_time_s},      {"flight", r.wall_time_s},  {"simulator", r.sim_wall_s},
                 {"flight_software", r.fsw_wall_s}, {"solver", r.solver_wall_s}};
  j["solves"] = solves;
  j["transitions"] = transitions;
  return j;
}

nlohmann::json ErroredResult(const Scenario& s, const std::string& reason, double wall_s,
                             const std::string& facility) {
  nlohmann::json j = Base(s, wall_s, facility);
  j["status"] = "errored";
  j["verdict"] = nullptr;
  j["reason"] = reason;
  j["failures"] = nlohmann::json::array();
  j["metrics"] = nlohmann::json::object();
  j["solves"] = nlohmann::json::array();
  j["transitions"] = nlohmann::json::array();
  return j;
}

std::string ResultKey(const std::string& id, const std::string& facility) {
  return facility == "fes" ? id : id + "." + facility;
}

std::string ResultPath(const std::string& out_dir, const std::string& id) {
  return out_dir + "/results/" + id + ".json";
}

void WriteResult(const std::string& out_dir, const std::string& id, const nlohmann::json& result) {
  const std::string path = ResultPath(out_dir, id);
  // Per-process temporary name: shards sharing a folder re-plan it at the same time (campaign-parallel
  // shards lost the manifest to "cannot rename manifest.csv.tmp"); the last rename wins, same content.
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << result.dump() << '\n';
    out.flush();
    if (!out) throw std::runtime_error(tmp + ": cannot write");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot rename " + tmp);
}

std::optional<nlohmann::json> ReadResult(const std::string& out_dir, const std::string& id, std::string& error) {
  error.clear();
  const std::string path = ResultPath(out_dir, id);
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ss.str());
  } catch (const std::exception& e) {
    error = "corrupt result file " + path + ": " + e.what();
    return std::nullopt;
  }
  const std::string row = id.substr(0, id.find('.'));  // ids have no '.'; "ID.svf-lockstep" is the SVF's
  const bool ok = j.is_object() && j.contains("id") && j["id"] == row && j.contains("status") &&
                  j["status"].is_string() && j.contains("metrics") && j["metrics"].is_object() &&
                  (j["status"] == "passed" || j["status"] == "failed" || j["status"] == "errored");
  if (!ok) {
    error = "corrupt result file " + path + ": not a result of row " + id;
    return std::nullopt;
  }
  return j;
}

}  // namespace fsvf::campaign
