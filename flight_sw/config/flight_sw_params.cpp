#include "flight_sw/config/flight_sw_params.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace fsvf::fsw {
namespace {

int PadIndex(ConfigNode& node, const std::string& key, const std::vector<Pad>& pads) {
  const std::string name = node.String(key);
  const int i = FindPad(pads, name);
  if (i < 0) {
    std::string list;
    for (const Pad& p : pads) list += (list.empty() ? "" : ", ") + p.name;
    node.Fail(key, "unknown pad '" + name + "' (pads: " + list + ")");
  }
  return i;
}

TimeNs Seconds(ConfigNode& node, const std::string& key, double dflt, Range range) {
  return SecondsToNs(node.Number(key, dflt, range));
}

}  // namespace

int FindPad(const std::vector<Pad>& pads, const std::string& name) {
  for (std::size_t i = 0; i < pads.size(); ++i) {
    if (pads[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

FlightSwParams ParseFlightSwParams(ConfigNode& n, std::vector<Pad> pads, double gnc_rate_hz) {
  FlightSwParams p;
  if (!(gnc_rate_hz > 0.0 && std::isfinite(gnc_rate_hz))) n.Fail("gnc_rate_hz", "must be > 0");
  p.gnc_rate_hz = gnc_rate_hz;
  p.period_ns = PeriodNs(gnc_rate_hz);

  p.engine_start_time_ns = Seconds(n, "engine_start_time_s", 1.0, Range::NonNegative());
  p.startup_timeout_ns = Seconds(n, "startup_timeout_s", 10.0, Range::Positive());
  p.idle_time_ns = Seconds(n, "idle_time_s", 5.0, Range::NonNegative());
  if (n.Has("shutdown_command_at_s")) {
    p.has_shutdown_command = true;
    p.shutdown_command_ns = Seconds(n, "shutdown_command_at_s", 0.0, Range::NonNegative());
  } else {
    n.Ignore("shutdown_command_at_s");
  }
  if (n.Has("inject_solver_failure_at_s")) {
    p.inject_solver_failure = true;
    p.inject_solver_failure_ns = Seconds(n, "inject_solver_failure_at_s", 0.0, Range::NonNegative());
  } else {
    n.Ignore("inject_solver_failure_at_s");
  }

  if (auto t = n.OptionalChild("takeoff")) {
    p.takeoff.climb_rate_mps = t->Number("climb_rate_mps", p.takeoff.climb_rate_mps, Range::Positive());
    p.takeoff.end_altitude_m = t->Number("end_altitude_m", p.takeoff.end_altitude_m, Range::Positive());
    t->Finish();
  }
  if (auto l = n.OptionalChild("landing")) {
    p.landing.descent_rate_mps =
        l->Number("descent_rate_mps", p.landing.descent_rate_mps, Range::Positive());
    p.landing.start_altitude_m =
        l->Number("start_altitude_m", p.landing.start_altitude_m, Range::Positive());
    p.landing.emergency_descent_rate_mps = l->Number(
        "emergency_descent_rate_mps", p.landing.emergency_descent_rate_mps, Range::Positive());
    p.landing.divert_max_distance_m =
        l->Number("divert_max_distance_m", p.landing.divert_max_distance_m, Range::NonNegative());
    p.landing.divert_min_height_m =
        l->Number("divert_min_height_m", p.landing.divert_min_height_m, Range::NonNegative());
    p.landing.divert_speed_mps =
        l->Number("divert_speed_mps", p.landing.divert_speed_mps, Range::Positive());
    l->Finish();
  }

  // Targets: pad names refer to the top-level pads list.
  TargetParams& tg = p.targets;
  tg.pads = std::move(pads);
  std::optional<ConfigNode> ascent_node;  // checked against the landing altitudes below
  {
    ConfigNode t = n.Child("targets");
    tg.takeoff_pad = t.Has("takeoff_pad") ? PadIndex(t, "takeoff_pad", tg.pads) : 0;
    if (!t.Has("takeoff_pad")) t.Ignore("takeoff_pad");
    tg.landing_pad = PadIndex(t, "landing_pad", tg.pads);
    if (auto a = t.OptionalChild("ascent")) {
      tg.has_ascent = true;
      tg.ascent_r_I_m = a->Vector3("r_I_m");
      tg.ascent_v_I_mps = a->Vector3("v_I_mps", Vec3::Zero());
      if (tg.ascent_r_I_m.x() <= 0.0) a->Fail("r_I_m", "ascent target must be above ground (Up > 0)");
      a->Finish();
      ascent_node = *a;
    }
    for (ConfigNode& a : t.List("abort_pads")) {
      tg.abort_pads.push_back(PadIndex(a, "pad", tg.pads));
      a.Finish();
    }
    TimeNs last = -1;
    for (ConfigNode& r : t.List("retargets")) {
      RetargetCommand c;
      c.t_ns = SecondsToNs(r.Number("t_s", Range::NonNegative()));
      if (c.t_ns <= last) r.Fail("t_s", "retargets must be in increasing time order");
      last = c.t_ns;
      c.pad_index = PadIndex(r, "pad", tg.pads);
      r.Finish();
      tg.retargets.push_back(c);
    }
    t.Finish();
  }

  if (auto r = n.OptionalChild("replan")) {
    ReplanParams& rp = p.replan;
    rp.planning_lead_s = r->Number("planning_lead_s", rp.planning_lead_s, Range::Positive());
    rp.tracking_error_r_m = r->Number("tracking_error_r_m", rp.tracking_error_r_m, Range::Positive());
    rp.tracking_error_v_mps =
        r->Number("tracking_error_v_mps", rp.tracking_error_v_mps, Range::Positive());
    rp.min_interval_s = r->Number("min_interval_s", rp.min_interval_s, Range::NonNegative());
    rp.min_remaining_s = r->Number("min_remaining_s", rp.min_remaining_s, Range::NonNegative());
    rp.thrust_change_fraction =
        r->Number("thrust_change_fraction", rp.thrust_change_fraction, Range{0.0, 1.0, true, true});
    rp.late_plan_max_s = r->Number("late_plan_max_s", rp.late_plan_max_s, Range::NonNegative());
    rp.first_plan_retries = r->Integer("first_plan_retries", rp.first_plan_retries, Range{0, 100});
    r->Finish();
  }

  if (auto m = n.OptionalChild("monitor")) {
    MonitorParams& mp = p.monitor;
    mp.hover_margin = m->Number("hover_margin", mp.hover_margin, Range::NonNegative());
    mp.descent_margin = m->Number("descent_margin", mp.descent_margin, Range::NonNegative());
    mp.confirm_s = m->Number("confirm_s", mp.confirm_s, Range::NonNegative());
    mp.fuel_reserve_factor =
        m->Number("fuel_reserve_factor", mp.fuel_reserve_factor, Range::NonNegative());
    mp.cannot_brake_speed_tol_mps =
        m->Number("cannot_brake_speed_tol_mps", mp.cannot_brake_speed_tol_mps, Range::NonNegative());
    mp.cannot_brake_confirm_s =
        m->Number("cannot_brake_confirm_s", mp.cannot_brake_confirm_s, Range::NonNegative());
    mp.cannot_brake_window_s =
        m->Number("cannot_brake_window_s", mp.cannot_brake_window_s, Range::NonNegative());
    m->Finish();
  }

  if (auto g = n.OptionalChild("guidance")) {
    GuidanceParams& gp = p.guidance;
    gp.solver.nodes = g->Integer("nodes", gp.solver.nodes, Range{guidance::kMinNodes, guidance::kMaxNodes});
    gp.solver.deadline_s = g->Number("deadline_s", gp.solver.deadline_s, Range::Positive());
    gp.solver.max_iterations = g->Integer("max_iterations", gp.solver.max_iterations, Range{1, 100000});
    gp.solver.tol = g->Number("tol", gp.solver.tol, Range::Positive());
    gp.solver.acceptable_tol = g->Number("acceptable_tol", gp.solver.acceptable_tol, Range::Positive());
    gp.solver.auto_min_error = g->Bool("auto_min_error", gp.solver.auto_min_error);
    gp.solver.kkt_solver = g->Choice("kkt_solver", {"stage", "mumps"},
                                  gp.solver.kkt_solver == guidance::KktSolver::kMumps ? "mumps" : "stage") == "mumps"
                         ? guidance::KktSolver::kMumps
                         : guidance::KktSolver::kStage;
    gp.lambda1 = g->Number("lambda1", gp.lambda1, Range::NonNegative());
    gp.lambda2 = g->Number("lambda2", gp.lambda2, Range::NonNegative());
    gp.glide_slope_rad =
        g->Number("glide_slope_deg", gp.glide_slope_rad * kRadToDeg, Range{0.0, 89.0}) * kDegToRad;
    gp.v_max_mps = g->Number("v_max_mps", gp.v_max_mps, Range::Positive());
    gp.r_tol_m = g->Number("r_tol_m", gp.r_tol_m, Range::Positive());
    gp.v_tol_mps = g->Number("v_tol_mps", gp.v_tol_mps, Range::Positive());
    gp.tilt_max_rad =
        g->Number("tilt_max_deg", gp.tilt_max_rad * kRadToDeg, Range{0.0, 89.0, true, false}) *
        kDegToRad;
    gp.tf_min_s = g->Number("tf_min_s", gp.tf_min_s, Range::Positive());
    gp.tf_max_s = g->Number("tf_max_s", gp.tf_max_s, Range::Positive());
    if (gp.tf_max_s <= gp.tf_min_s) g->Fail("tf_max_s", "must be greater than tf_min_s");
    gp.descent_final_altitude_m =
        g->Number("descent_final_altitude_m", gp.descent_final_altitude_m, Range::NonNegative());
    gp.descent_final_speed_mps =
        g->Number("descent_final_speed_mps", gp.descent_final_speed_mps, Range::NonNegative());
    gp.descent_thrust_reserve =
        g->Number("descent_thrust_reserve", gp.descent_thrust_reserve, Range{0.0, 0.5, false, true});
    gp.enable_glide_slope = g->Bool("enable_glide_slope", gp.enable_glide_slope);
    gp.enable_max_speed = g->Bool("enable_max_speed", gp.enable_max_speed);
    gp.enable_thrust_rate = g->Bool("enable_thrust_rate", gp.enable_thrust_rate);
    gp.enable_altitude_thrust = g->Bool("enable_altitude_thrust", gp.enable_altitude_thrust);
    g->Finish();
  }

  // The one call site of the control engineer's parser.
  if (auto c = n.OptionalChild("control")) {
    p.control = control::ParseControlParams(*c);
  }
  p.control.period_s = NsToSeconds(p.period_ns);

  // An ascent target at or below the height where takeoff guidance hands over, or where landing
  // guidance takes over over any pad the descent may fly to, makes the descent plan start inside
  // landing guidance: the vehicle would land vertically where the ascent ended (tens of metres off).
  if (ascent_node) {
    const double up = tg.ascent_r_I_m.x();
    const double over_pad_m = std::max(p.landing.start_altitude_m, p.guidance.descent_final_altitude_m);
    std::vector<int> pads_flown = {tg.landing_pad};
    for (const RetargetCommand& r : tg.retargets) pads_flown.push_back(r.pad_index);
    for (const int i : pads_flown) {
      const Pad& pad = tg.pads[static_cast<std::size_t>(i)];
      const double min_up = pad.r_I_m.x() + over_pad_m;
      if (!(up > min_up)) {
        ascent_node->Fail("r_I_m", "ascent target Up " + FormatShortest(up) +
                                       " m must be above the altitude where landing guidance takes over (" +
                                       FormatShortest(min_up) + " m over pad '" + pad.name +
                                       "': landing.start_altitude_m / guidance.descent_final_altitude_m)");
      }
    }
    const double takeoff_up = tg.pads[static_cast<std::size_t>(tg.takeoff_pad)].r_I_m.x() +
                              p.takeoff.end_altitude_m;
    if (!(up > takeoff_up)) {
      ascent_node->Fail("r_I_m", "ascent target Up " + FormatShortest(up) +
                                     " m must be above the end of takeoff guidance (" +
                                     FormatShortest(takeoff_up) + " m: takeoff pad + takeoff.end_altitude_m)");
    }
  }

  n.Finish();
  return p;
}

FlightSwParams ParseMissionFlightSw(ConfigNode& root, const MissionHeader& header) {
  ConfigNode fsw = root.Child("flight_sw");
  return ParseFlightSwParams(fsw, header.pads, header.gnc_rate_hz);
}

}  // namespace fsvf::fsw
