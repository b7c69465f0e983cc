#include "flight_sw/core/plan_record.hpp"

#include "common/math/types.hpp"

namespace fsvf::fsw {

PlanRecord MakePlanRecord(const guidance::PlanRequest& request, const guidance::PlanResult& result) {
  PlanRecord s;
  const guidance::SolveResult& r = result.result;
  s.id = request.id;
  s.reason = request.reason;
  s.t_request_s = NsToSeconds(request.t_request_ns);
  s.t_apply_s = NsToSeconds(request.t_apply_ns);
  s.status = guidance::ToString(r.status);
  s.kind = guidance::ToString(r.kind);
  s.solve_ms = r.solve_ms;
  s.tf_s = r.tf_s;
  s.fuel_kg = r.fuel_kg;
  s.max_violation = r.max_violation;
  s.landing_error_m = r.landing_error_m;
  s.iterations = r.iterations;
  s.kkt_fallbacks = r.kkt_fallbacks;
  for (const auto& p : r.trajectory.points) s.r_I_m.push_back({p.r_I_m[0], p.r_I_m[1], p.r_I_m[2]});
  return s;
}

void MarkApplied(const std::vector<MvmEvent>& events, std::vector<PlanRecord>& records) {
  for (const MvmEvent& e : events) {
    if (e.kind != MvmEventKind::kPlanApplied) continue;
    for (PlanRecord& r : records) r.applied |= r.id == e.plan_id;
  }
}

nlohmann::json PlanRecordsJson(const std::vector<PlanRecord>& records) {
  nlohmann::json solves = nlohmann::json::array();
  for (const auto& s : records) {
    solves.push_back({{"id", s.id}, {"reason", s.reason}, {"t_request_s", s.t_request_s},
                      {"t_apply_s", s.t_apply_s}, {"status", s.status}, {"kind", s.kind},
                      {"solve_ms", s.solve_ms}, {"iterations", s.iterations}, {"tf_s", s.tf_s},
                      {"fuel_kg", s.fuel_kg}, {"max_violation", s.max_violation},
                      {"planned_landing_error_m", s.landing_error_m}, {"kkt_fallbacks", s.kkt_fallbacks},
                      {"applied", s.applied}});
  }
  return solves;
}

nlohmann::json PlansJson(const std::string& title, const FlightSwParams& params,
                         const std::vector<PlanRecord>& records) {
  nlohmann::json pads = nlohmann::json::array();
  const auto& t = params.targets;
  for (std::size_t i = 0; i < t.pads.size(); ++i) {
    const auto& p = t.pads[i];
    const bool is_takeoff = static_cast<int>(i) == t.takeoff_pad;
    const bool is_landing = static_cast<int>(i) == t.landing_pad;
    bool is_retarget = false;
    for (const auto& rt : t.retargets) is_retarget |= rt.pad_index == static_cast<int>(i);
    const std::string role = is_takeoff ? "takeoff" : (is_landing || is_retarget) ? "landing" : "abort";
    pads.push_back({{"name", role == p.name ? p.name : role},
                    {"pad", p.name},
                    {"r_I_m", {p.r_I_m[0], p.r_I_m[1], p.r_I_m[2]}},
                    {"cone", !is_takeoff}});
  }
  nlohmann::json plans = nlohmann::json::array();
  for (const auto& s : records) {
    plans.push_back({{"id", s.id}, {"reason", s.reason}, {"status", s.status}, {"kind", s.kind},
                     {"t_apply_s", s.t_apply_s}, {"applied", s.applied}, {"r_I_m", s.r_I_m}});
  }
  return {{"title", title},
          {"glide_slope_deg", params.guidance.glide_slope_rad * kRadToDeg},
          {"pads", pads},
          {"plans", plans}};
}

}  // namespace fsvf::fsw
