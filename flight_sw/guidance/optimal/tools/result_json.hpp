#pragma once
// JSON form of a SolveResult (guidance_plan --json, guidance_bench).
#include <cmath>

#include <nlohmann/json.hpp>

#include "flight_sw/guidance/optimal/optimal_guidance.hpp"

namespace fsvf::guidance {

inline nlohmann::json ToJson(const SolveResult& r) {
  nlohmann::json j;
  // NaN (an absent fact) is written as null.
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  j["status"] = ToString(r.status);
  j["infeasibility"] = ToString(r.infeasibility);
  j["kind"] = ToString(r.kind);
  j["tf_s"] = r.tf_s;
  j["fuel_kg"] = r.fuel_kg;
  j["iterations"] = r.iterations;
  j["solves"] = r.solves;
  j["solve_ms"] = r.solve_ms;
  j["max_violation"] = r.max_violation;
  j["restoration_phase"] = r.restoration_phase;
  j["kkt_fallbacks"] = r.kkt_fallbacks;
  j["landing_error_m"] = num(r.landing_error_m);
  j["glide_cone_softened"] = r.glide_cone_softened;
  // Worst margins of the plan re-integrated between nodes (negative: violated between nodes).
  j["worst_margins"] = {{"cone_m", num(r.worst_cone_margin_m)},
                        {"tilt_rad", num(r.worst_tilt_margin_rad)},
                        {"speed_mps", num(r.worst_speed_margin_mps)},
                        {"thrust_N", num(r.worst_thrust_margin_N)},
                        {"altitude_m", num(r.worst_altitude_margin_m)}};
  j["message"] = r.message;
  nlohmann::json t = nlohmann::json::array(), rr = nlohmann::json::array(), vv = nlohmann::json::array(),
                 tt = nlohmann::json::array(), mm = nlohmann::json::array();
  for (const TrajectoryPoint& p : r.trajectory.points) {
    t.push_back(p.t_s);
    rr.push_back({p.r_I_m[0], p.r_I_m[1], p.r_I_m[2]});
    vv.push_back({p.v_I_mps[0], p.v_I_mps[1], p.v_I_mps[2]});
    tt.push_back({p.thrust_I_N[0], p.thrust_I_N[1], p.thrust_I_N[2]});
    mm.push_back(p.mass_kg);
  }
  j["trajectory"] = {{"t_s", t}, {"r_I_m", rr}, {"v_I_mps", vv}, {"thrust_I_N", tt}, {"mass_kg", mm}};
  return j;
}

}  // namespace fsvf::guidance
