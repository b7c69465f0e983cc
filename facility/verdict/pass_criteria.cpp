#include "facility/verdict/pass_criteria.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace fsvf::facility {

const char* ToString(ExpectedOutcome e) {
  switch (e) {
    case ExpectedOutcome::kLanding: return "landing";
    case ExpectedOutcome::kEmergencyLanding: return "emergency_landing";
    case ExpectedOutcome::kMinErrorLanding: return "min_error_landing";
    case ExpectedOutcome::kNoTakeoff: return "no_takeoff";
    case ExpectedOutcome::kDeclaredInfeasible: return "declared_infeasible";
  }
  return "?";
}

PassCriteria ParsePassCriteria(ConfigNode& n) {
  PassCriteria c;
  const std::string e =
      n.Choice("expect", {"landing", "emergency_landing", "min_error_landing", "no_takeoff",
                          "declared_infeasible"});
  if (e == "landing") c.expect = ExpectedOutcome::kLanding;
  if (e == "emergency_landing") c.expect = ExpectedOutcome::kEmergencyLanding;
  if (e == "min_error_landing") c.expect = ExpectedOutcome::kMinErrorLanding;
  if (e == "no_takeoff") c.expect = ExpectedOutcome::kNoTakeoff;
  if (e == "declared_infeasible") {
    c.expect = ExpectedOutcome::kDeclaredInfeasible;
    c.infeasibility = n.Choice("infeasibility", {"thrust_below_weight", "min_thrust_above_weight",
                                                 "fuel_short", "unreachable"});
    if (n.Has("declare_by_s")) c.declare_by_s = n.Number("declare_by_s", Range::NonNegative());
    else n.Ignore("declare_by_s");
    c.safe_touchdown = n.Bool("safe_touchdown", false);
  } else {
    if (n.Has("infeasibility")) n.Fail("infeasibility", "only with expect: declared_infeasible");
    if (n.Has("declare_by_s")) n.Fail("declare_by_s", "only with expect: declared_infeasible");
    if (n.Has("safe_touchdown")) n.Fail("safe_touchdown", "only with expect: declared_infeasible");
  }
  if (c.expect == ExpectedOutcome::kLanding) {
    c.allow_cannot_brake = n.Bool("allow_cannot_brake", false);
    if (c.allow_cannot_brake) {
      c.cannot_brake_declare_within_s =
          n.Number("cannot_brake_declare_within_s", c.cannot_brake_declare_within_s, Range::Positive());
      c.cannot_brake_speed_margin_mps =
          n.Number("cannot_brake_speed_margin_mps", c.cannot_brake_speed_margin_mps, Range::NonNegative());
    } else {
      for (const char* k : {"cannot_brake_declare_within_s", "cannot_brake_speed_margin_mps"}) {
        if (n.Has(k)) n.Fail(k, "only with allow_cannot_brake: true");
      }
    }
  } else {
    for (const char* k : {"allow_cannot_brake", "cannot_brake_declare_within_s", "cannot_brake_speed_margin_mps"}) {
      if (n.Has(k)) n.Fail(k, "only with expect: landing");
    }
  }
  c.landing_pad = n.String("landing_pad", c.landing_pad);
  c.landing_error_max_m = n.Number("landing_error_max_m", c.landing_error_max_m, Range::Positive());
  c.touchdown_vz_mps = n.Number("touchdown_vz_mps", c.touchdown_vz_mps, Range::Positive());
  c.touchdown_vz_tol_mps = n.Number("touchdown_vz_tol_mps", c.touchdown_vz_tol_mps, Range::Positive());
  c.tilt_max_deg = n.Number("tilt_max_deg", c.tilt_max_deg, Range::Between(0.0, 90.0));
  c.rate_norm_max_dps = n.Number("rate_norm_max_dps", c.rate_norm_max_dps, Range::Positive());
  c.min_plans_applied = n.Integer("min_plans_applied", c.min_plans_applied, Range::Between(0, 1000));
  if (n.Has("required_plan_reasons")) {
    const std::vector<std::string> known = {"first_plan", "phase_change", "tracking_error",
                                            "propulsion_fault", "retarget", "retry"};
    c.required_plan_reasons = n.Strings("required_plan_reasons", known);
  }
  c.ground_altitude_max_m =
      n.Number("ground_altitude_max_m", c.ground_altitude_max_m, Range::Positive());
  n.Finish();
  return c;
}

namespace {

// The truth's certificate: ideal braking from the fault state cannot reach the soft speed.
bool Certified(const PassCriteria& c, const run::BrakingBoundFacts& b) {
  return b.min_touchdown_speed_mps && *b.min_touchdown_speed_mps > c.touchdown_vz_mps + c.touchdown_vz_tol_mps;
}

std::string FaultState(const run::BrakingBoundFacts& b) {
  return fmt::format("({:.2f} m, {:.2f} m/s)", b.height_m, b.v_up_mps);
}

// `allow_cannot_brake` and the flight declared cannot_brake: accepted only on the truth's certificate.
Verdict EvaluateCannotBrake(const PassCriteria& c, const FlightFacts& f) {
  Verdict v;
  auto fail = [&v](std::string s) { v.failures.push_back(std::move(s)); };
  const std::string at = f.declared_at_s ? fmt::format(" at {:.2f} s", *f.declared_at_s) : "";
  if (!f.braking_bound) {
    fail("declared cannot_brake" + at + " without a propulsion fault");
    return v;
  }
  const run::BrakingBoundFacts& b = *f.braking_bound;
  const double soft = c.touchdown_vz_mps + c.touchdown_vz_tol_mps;
  if (!Certified(c, b)) {
    const std::string from = "ideal braking from the fault state " + FaultState(b);
    if (b.soft_at_height_m) {
      fail(fmt::format("declared cannot_brake{}, but {} reaches {:.2f} m/s at {:.2f} m", at, from, b.soft_speed_mps,
                       *b.soft_at_height_m));
    } else if (b.min_touchdown_speed_mps) {
      fail(fmt::format("declared cannot_brake{}, but {} touches down at {:.3f} m/s <= {:.2f} m/s", at, from,
                       *b.min_touchdown_speed_mps, soft));
    } else {
      fail(fmt::format("declared cannot_brake{}, but {} gives no certificate (neither braked nor down within "
                       "the time cap)", at, from));
    }
    return v;
  }
  if (!f.declared_at_s) {
    fail("declared cannot_brake without a time");
  } else {
    const double t = *f.declared_at_s;
    if (t < b.t_fault_s) {
      fail(fmt::format("declared cannot_brake at {:.2f} s, before the propulsion fault at {:.2f} s", t, b.t_fault_s));
    } else if (t > b.t_fault_s + c.cannot_brake_declare_within_s) {
      fail(fmt::format("declared cannot_brake at {:.2f} s, more than {:.2f} s after the propulsion fault at {:.2f} s",
                       t, c.cannot_brake_declare_within_s, b.t_fault_s));
    }
    if (f.touchdown_t_s && !(t < *f.touchdown_t_s)) {
      fail(fmt::format("declared cannot_brake at {:.2f} s, not before the touchdown at {:.2f} s", t, *f.touchdown_t_s));
    }
  }
  if (!f.safe_action || *f.safe_action != "vertical_landing") {
    fail("cannot_brake: safe action " + f.safe_action.value_or("none") + ", expected vertical_landing");
  }
  // The vehicle lands vertically where it can: landing error and pad are not judged.
  if (!f.touched_down || !f.touchdown_vz_mps || !f.tilt_deg || !f.rate_norm_dps) {
    fail("cannot_brake: no touchdown");
  } else {
    const double limit = *b.min_touchdown_speed_mps + c.cannot_brake_speed_margin_mps;
    if (*f.touchdown_vz_mps > limit) {
      fail(fmt::format("cannot_brake: touchdown vertical speed {:.3f} m/s > the ideal-braking bound {:.3f} + "
                       "{:.2f} m/s", *f.touchdown_vz_mps, *b.min_touchdown_speed_mps, c.cannot_brake_speed_margin_mps));
    }
    if (*f.tilt_deg > c.tilt_max_deg) {
      fail(fmt::format("cannot_brake: tilt at touchdown {:.2f} deg > {:.2f} deg", *f.tilt_deg, c.tilt_max_deg));
    }
    if (*f.rate_norm_dps > c.rate_norm_max_dps) {
      fail(fmt::format("cannot_brake: angular rate norm at touchdown {:.2f} deg/s > {:.2f} deg/s", *f.rate_norm_dps,
                       c.rate_norm_max_dps));
    }
  }
  v.pass = v.failures.empty();
  if (v.pass) v.declared_infeasibility = "cannot_brake";
  return v;
}

}  // namespace

Verdict Evaluate(const PassCriteria& c, const FlightFacts& f) {
  if (c.expect == ExpectedOutcome::kLanding && c.allow_cannot_brake && f.declared_infeasibility &&
      *f.declared_infeasibility == "cannot_brake") {
    return EvaluateCannotBrake(c, f);
  }
  Verdict v;
  auto fail = [&v](std::string s) { v.failures.push_back(std::move(s)); };
  if (c.expect == ExpectedOutcome::kDeclaredInfeasible) {
    // Declared and handled: the expected reason, in time (before any touchdown, and by declare_by_s),
    // with a safe action. Touchdown accuracy is not judged: the mission could not be flown.
    if (!f.declared_infeasibility) {
      fail(f.touched_down ? fmt::format("expected a declared infeasibility ({}): none was declared "
                                        "(undeclared touchdown at {:.3f} m/s)",
                                        c.infeasibility, f.touchdown_vz_mps.value_or(0.0))
                          : fmt::format("expected a declared infeasibility ({}): none was declared",
                                        c.infeasibility));
      v.pass = false;
      return v;
    }
    if (*f.declared_infeasibility != c.infeasibility) {
      fail(fmt::format("declared {}, the mission expects {}", *f.declared_infeasibility, c.infeasibility));
    }
    if (!f.safe_action || f.safe_action->empty()) fail("declared without a safe action");
    if (f.declared_at_s && f.touchdown_t_s && !(*f.declared_at_s < *f.touchdown_t_s)) {
      fail(fmt::format("declared at {:.2f} s, not before the touchdown at {:.2f} s", *f.declared_at_s,
                       *f.touchdown_t_s));
    }
    if (c.declare_by_s && f.declared_at_s && *f.declared_at_s > *c.declare_by_s) {
      fail(fmt::format("declared at {:.2f} s, later than {:.2f} s", *f.declared_at_s, *c.declare_by_s));
    }
    // The safe action is a landing: declared in time means it still lands softly (a tank run dry
    // after the declaration falls: the declaration came too late).
    if (c.safe_touchdown) {
      if (!f.touched_down || !f.touchdown_vz_mps || !f.tilt_deg || !f.rate_norm_dps) {
        fail("safe action: no touchdown");
      } else {
        if (std::fabs(*f.touchdown_vz_mps - c.touchdown_vz_mps) > c.touchdown_vz_tol_mps) {
          fail(fmt::format("safe action: touchdown vertical speed {:.3f} m/s outside {:.2f} +/- {:.2f} m/s",
                           *f.touchdown_vz_mps, c.touchdown_vz_mps, c.touchdown_vz_tol_mps));
        }
        if (*f.tilt_deg > c.tilt_max_deg) {
          fail(fmt::format("safe action: tilt at touchdown {:.2f} deg > {:.2f} deg", *f.tilt_deg,
                           c.tilt_max_deg));
        }
        if (*f.rate_norm_dps > c.rate_norm_max_dps) {
          fail(fmt::format("safe action: angular rate norm at touchdown {:.2f} deg/s > {:.2f} deg/s",
                           *f.rate_norm_dps, c.rate_norm_max_dps));
        }
      }
    }
    v.pass = v.failures.empty();
    if (v.pass) v.declared_infeasibility = c.infeasibility;
    return v;
  }
  // A feasible mission declared infeasible is a flight-software failure.
  if (f.declared_infeasibility && *f.declared_infeasibility != "unreachable") {
    fail(fmt::format("declared infeasible ({}) at {:.2f} s, the mission expects {}",
                     *f.declared_infeasibility, f.declared_at_s.value_or(0.0), ToString(c.expect)));
  }
  if (c.expect == ExpectedOutcome::kNoTakeoff) {
    if (f.ever_airborne || f.max_altitude_m > c.ground_altitude_max_m) {
      fail(fmt::format("expected no takeoff, but the vehicle rose to {:.2f} m", f.max_altitude_m));
    }
    if (f.final_mode != 4 && f.final_mode != -1) {
      fail(fmt::format("expected to end idle (4) or engine off (-1), ended in mode {}", f.final_mode));
    }
    v.pass = v.failures.empty();
    return v;
  }
  if (!f.touched_down || !f.landing_error_m || !f.touchdown_vz_mps || !f.tilt_deg || !f.rate_norm_dps) {
    fail("no touchdown");
    v.pass = false;
    return v;
  }
  if (f.touchdown_pad && *f.touchdown_pad != c.landing_pad) {
    fail(fmt::format("touched down nearest pad {}, the criteria's pad is {}", *f.touchdown_pad,
                     c.landing_pad));
  }
  if (*f.landing_error_m > c.landing_error_max_m) {
    fail(fmt::format("landing error {:.3f} m > {:.3f} m (pad {})", *f.landing_error_m,
                     c.landing_error_max_m, c.landing_pad));
  }
  if (std::fabs(*f.touchdown_vz_mps - c.touchdown_vz_mps) > c.touchdown_vz_tol_mps) {
    fail(fmt::format("touchdown vertical speed {:.3f} m/s outside {:.2f} +/- {:.2f} m/s",
                     *f.touchdown_vz_mps, c.touchdown_vz_mps, c.touchdown_vz_tol_mps));
  }
  if (*f.tilt_deg > c.tilt_max_deg) {
    fail(fmt::format("tilt at touchdown {:.2f} deg > {:.2f} deg", *f.tilt_deg, c.tilt_max_deg));
  }
  if (*f.rate_norm_dps > c.rate_norm_max_dps) {
    fail(fmt::format("angular rate norm at touchdown {:.2f} deg/s > {:.2f} deg/s", *f.rate_norm_dps,
                     c.rate_norm_max_dps));
  }
  if (f.plans_applied < c.min_plans_applied) {
    fail(fmt::format("{} plans applied, at least {} required", f.plans_applied, c.min_plans_applied));
  }
  for (const auto& r : c.required_plan_reasons) {
    if (std::find(f.plan_reasons.begin(), f.plan_reasons.end(), r) == f.plan_reasons.end()) {
      fail("no plan applied for reason " + r);
    }
  }
  if (c.expect == ExpectedOutcome::kEmergencyLanding && !f.emergency) {
    fail("expected an emergency landing, none was declared");
  }
  if (c.expect == ExpectedOutcome::kMinErrorLanding && !f.min_error_used) {
    fail("expected the min-landing-error guidance, it was not used");
  }
  // A min-error plan that reached the pad (< 0.1 m, the pad_status event) is a plan to the pad: the
  // glide-cone fallback of the guidance (docs/guidance.md). One that missed it declared the pad
  // unreachable: that is what `landing` forbids.
  const bool unreachable = f.declared_infeasibility && *f.declared_infeasibility == "unreachable";
  if (c.expect == ExpectedOutcome::kLanding && (f.emergency || unreachable)) {
    fail(f.emergency ? "unexpected emergency landing"
                     : "pad declared unreachable (the min-landing-error plan missed it)");
  }
  // Not declared although the truth certifies that no soft landing existed: the reviewer's hint that
  // this is the flight software's detection failure, not a guidance or control one.
  if (c.expect == ExpectedOutcome::kLanding && c.allow_cannot_brake && !v.failures.empty() &&
      !f.declared_infeasibility && f.braking_bound && Certified(c, *f.braking_bound)) {
    const run::BrakingBoundFacts& b = *f.braking_bound;
    fail(fmt::format("the truth certifies no soft landing existed after the propulsion fault at {:.2f} s (ideal "
                     "braking from {} touches down at {:.3f} m/s) and cannot_brake was not declared",
                     b.t_fault_s, FaultState(b), *b.min_touchdown_speed_mps));
  }
  v.pass = v.failures.empty();
  return v;
}

FlightFacts JoinFacts(const PassCriteria& c, const std::vector<PadParams>& pads,
                      const run::SimFacts& sim, const run::FswFacts& fsw) {
  FlightFacts f;
  f.ever_airborne = sim.ever_airborne;
  f.max_altitude_m = sim.max_altitude_m;
  f.fuel_used_kg = sim.FuelUsedKg();
  if (sim.touchdown) {
    const run::TouchdownFacts& td = *sim.touchdown;
    f.touched_down = true;
    const PadParams* closest = nullptr;
    double closest_m = 0.0;
    for (const PadParams& p : pads) {
      const double d = (p.r_I_m - td.r_I_m).tail<2>().norm();
      if (closest == nullptr || d < closest_m) {
        closest = &p;
        closest_m = d;
      }
    }
    if (closest != nullptr) f.touchdown_pad = closest->name;
    for (const PadParams& p : pads) {
      if (p.name == c.landing_pad) f.landing_error_m = (td.r_I_m - p.r_I_m).tail<2>().norm();
    }
    f.touchdown_vz_mps = -td.vertical_speed_mps;
    f.tilt_deg = td.tilt_deg;
    f.rate_norm_dps = td.rate_norm_dps;
  }
  f.plans_applied = fsw.PlansApplied();
  f.plan_reasons = fsw.AppliedReasons();
  f.min_error_used = fsw.MinErrorUsed();
  f.emergency = fsw.emergency;
  f.final_mode = fsw.final_mode;
  if (sim.touchdown) f.touchdown_t_s = sim.touchdown->t_s;
  f.declared_infeasibility = fsw.declared_infeasibility;
  f.declared_at_s = fsw.declared_at_s;
  f.safe_action = fsw.safe_action;
  f.braking_bound = sim.braking_bound;
  return f;
}

void Judge(const PassCriteria& c, const std::vector<PadParams>& pads, run::RunRecord& record) {
  if (!record.sim || !record.fsw) {
    throw std::logic_error("Judge: the record lacks the simulator's or the flight software's facts");
  }
  record.facts = JoinFacts(c, pads, *record.sim, *record.fsw);
  record.verdict = Evaluate(c, *record.facts);
  record.criteria = ToJson(c);
}

std::string OneLineSummary(const run::RunRecord& r) {
  // "PASS" for a pass (terminals and scripts read it); otherwise the outcome in words.
  const bool plain_pass = r.valid && r.verdict && r.verdict->pass && !r.verdict->declared_infeasibility;
  std::string s = fmt::format("{} ({}): {}", r.mission, run::RunKindLabel(r.kind),
                              plain_pass ? run::VerdictText(r) : run::OutcomeText(r));
  if (r.facts) {
    const run::FlightFacts& f = *r.facts;
    if (f.landing_error_m) {
      s += fmt::format("  landing error {:.3f} m  vz {:.3f} m/s  tilt {:.2f} deg", *f.landing_error_m,
                       *f.touchdown_vz_mps, *f.tilt_deg);
    } else {
      s += "  no touchdown";
    }
    if (f.fuel_used_kg) s += fmt::format("  fuel {:.3f} kg", *f.fuel_used_kg);
    s += fmt::format("  {} plans applied", f.plans_applied);
  }
  if (r.realtime_factor && r.kind == run::RunKind::kFes) s += fmt::format("  realtime x{:.0f}", *r.realtime_factor);
  if (r.command_digest) s += "  digest " + *r.command_digest;
  return s;
}

nlohmann::json ToJson(const PassCriteria& c) {
  return {{"expect", ToString(c.expect)},
          {"landing_pad", c.landing_pad},
          {"landing_error_max_m", c.landing_error_max_m},
          {"touchdown_vz_mps", c.touchdown_vz_mps},
          {"touchdown_vz_tol_mps", c.touchdown_vz_tol_mps},
          {"tilt_max_deg", c.tilt_max_deg},
          {"rate_norm_max_dps", c.rate_norm_max_dps},
          {"min_plans_applied", c.min_plans_applied},
          {"required_plan_reasons", c.required_plan_reasons},
          {"ground_altitude_max_m", c.ground_altitude_max_m},
          {"infeasibility", c.infeasibility.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.infeasibility)},
          {"declare_by_s", c.declare_by_s ? nlohmann::json(*c.declare_by_s) : nlohmann::json(nullptr)},
          {"safe_touchdown", c.safe_touchdown},
          {"allow_cannot_brake", c.allow_cannot_brake},
          {"cannot_brake_declare_within_s",
           c.allow_cannot_brake ? nlohmann::json(c.cannot_brake_declare_within_s) : nlohmann::json(nullptr)},
          {"cannot_brake_speed_margin_mps",
           c.allow_cannot_brake ? nlohmann::json(c.cannot_brake_speed_margin_mps) : nlohmann::json(nullptr)}};
}

}  // namespace fsvf::facility
