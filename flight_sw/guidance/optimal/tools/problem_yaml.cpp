#include "flight_sw/guidance/optimal/tools/problem_yaml.hpp"

namespace fsvf::guidance {

GuidanceCase ReadGuidanceCase(ConfigNode& root) {
  GuidanceCase c;
  OptimalProblem& p = c.problem;
  c.name = root.String("name", "unnamed");
  p.gravity_I_mps2 = root.Vector3("gravity_I_mps2", Vec3(-9.80665, 0.0, 0.0));

  ConfigNode veh = root.Child("vehicle");
  p.mass_kg = veh.Number("mass_kg", Range::Positive());
  p.mass_dry_kg = veh.Number("mass_dry_kg", Range::Positive());
  p.alpha_s_per_m = veh.Number("alpha_s_per_m", Range::Positive());
  p.thrust_min_N = veh.Number("thrust_min_N", Range::NonNegative());
  p.thrust_max_N = veh.Number("thrust_max_N", Range::Positive());
  p.thrust_rate_max_Nps = veh.Number("thrust_rate_max_Nps", Range::Positive());
  p.tilt_max_rad = veh.Number("tilt_max_deg", Range{0.0, 180.0, true, false}) * kDegToRad;
  p.beta_per_m = veh.Number("beta_per_m", 0.0, Range::NonNegative());
  p.nu_D = veh.Number("nu_D", 0.0, Range{0.0, 1.0, false, true});
  veh.Finish();

  ConfigNode ini = root.Child("initial");
  p.r0_I_m = ini.Vector3("r_I_m");
  p.v0_I_mps = ini.Vector3("v_I_mps");
  // Default current thrust: hover (cancels gravity). "free": node 0's thrust is a variable (planning
  // from rest, comparison with convex optima); the hover thrust is then only the initial guess.
  const Vec3 hover_N = -p.gravity_I_mps2 * p.mass_kg;
  if (!ini.Has("thrust_I_N")) {
    p.thrust0_I_N = ini.Vector3("thrust_I_N", hover_N);
  } else {
    try {
      p.thrust0_I_N = ini.Vector3("thrust_I_N");
    } catch (const ConfigError& not_a_vector) {
      std::string word;
      try {
        word = ini.String("thrust_I_N");
      } catch (const ConfigError&) {
        throw not_a_vector;
      }
      if (word != "free") ini.Fail("thrust_I_N", "expected [x, y, z] in N or 'free'");
      p.thrust0_free = true;
      p.thrust0_I_N = hover_N;
    }
  }
  ini.Finish();

  ConfigNode tgt = root.Child("target");
  p.rf_I_m = tgt.Vector3("r_I_m");
  p.vf_I_mps = tgt.Vector3("v_I_mps");
  p.r_tol_m = tgt.Number("r_tol_m", 0.1, Range::NonNegative());
  p.v_tol_mps = tgt.Number("v_tol_mps", 0.05, Range::NonNegative());
  tgt.Finish();

  ConfigNode con = root.Child("constraints");
  p.glide_apex_I_m = con.Vector3("glide_apex_I_m");
  p.glide_slope_rad = con.Number("glide_slope_deg", Range{0.0, 90.0, false, true}) * kDegToRad;
  p.v_max_mps = con.Number("v_max_mps", Range::Positive());
  p.enable_glide_slope = con.Bool("enable_glide_slope", true);
  p.enable_max_speed = con.Bool("enable_max_speed", true);
  p.enable_tilt = con.Bool("enable_tilt", true);
  p.enable_thrust_rate = con.Bool("enable_thrust_rate", true);
  p.enable_altitude_thrust = con.Bool("enable_altitude_thrust", true);
  con.Finish();

  ConfigNode cost = root.Child("cost");
  p.lambda1 = cost.Number("lambda1", 1e-3, Range::NonNegative());
  p.lambda2 = cost.Number("lambda2", 10.0, Range::NonNegative());
  p.kind = cost.Choice("kind", {"min_fuel", "min_landing_error"}, "min_fuel") == "min_fuel"
               ? ProblemKind::kMinFuel
               : ProblemKind::kMinLandingError;
  cost.Finish();

  ConfigNode tm = root.Child("time");
  p.tf_min_s = tm.Number("tf_min_s", 5.0, Range::Positive());
  p.tf_max_s = tm.Number("tf_max_s", 120.0, Range::Positive());
  if (p.tf_max_s < p.tf_min_s) tm.Fail("tf_max_s", "must be >= tf_min_s");
  tm.Finish();

  if (auto so = root.OptionalChild("solver")) {
    SolverOptions& s = c.solver;
    s.nodes = so->Integer("nodes", s.nodes, Range::Between(kMinNodes, kMaxNodes));
    s.deadline_s = so->Number("deadline_s", s.deadline_s, Range::Positive());
    s.max_iterations = so->Integer("max_iterations", s.max_iterations, Range::Between(1, 100000));
    s.tol = so->Number("tol", s.tol, Range::Positive());
    s.acceptable_tol = so->Number("acceptable_tol", s.acceptable_tol, Range::Positive());
    s.auto_min_error = so->Bool("auto_min_error", s.auto_min_error);
    s.kkt_solver = so->Choice("kkt_solver", {"stage", "mumps"},
                                  s.kkt_solver == KktSolver::kMumps ? "mumps" : "stage") == "mumps"
                         ? KktSolver::kMumps
                         : KktSolver::kStage;
    s.print_level = so->Integer("print_level", s.print_level, Range::Between(0, 12));
    so->Finish();
  }
  if (p.mass_kg < p.mass_dry_kg) root.Child("vehicle").Fail("mass_kg", "below mass_dry_kg");
  if (p.thrust_min_N > p.thrust_max_N) root.Child("vehicle").Fail("thrust_min_N", "above thrust_max_N");
  root.Finish();
  return c;
}

GuidanceCase LoadGuidanceCase(const std::string& path) {
  ConfigNode root = ConfigNode::LoadFile(path);
  return ReadGuidanceCase(root);
}

}  // namespace fsvf::guidance
