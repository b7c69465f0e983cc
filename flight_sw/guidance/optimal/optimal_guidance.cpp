#include "flight_sw/guidance/optimal/optimal_guidance.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpRegOptions.hpp>
#include <coin/IpSolveStatistics.hpp>

#include "flight_sw/guidance/optimal/guidance_nlp.hpp"
#include "flight_sw/guidance/optimal/ipopt_task_clock.hpp"
#include "flight_sw/guidance/optimal/ma27_adapter.hpp"

namespace fsvf::guidance {

const char* ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kSuccess: return "success";
    case SolveStatus::kAcceptable: return "acceptable";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kDeadline: return "deadline";
    case SolveStatus::kNumericalFailure: return "numerical_failure";
    case SolveStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

const char* ToString(Infeasibility why) {
  switch (why) {
    case Infeasibility::kNone: return "none";
    case Infeasibility::kThrustBelowWeight: return "thrust_below_weight";
    case Infeasibility::kMinThrustAboveWeight: return "min_thrust_above_weight";
    case Infeasibility::kUnreachable: return "unreachable";
    case Infeasibility::kGlideCone: return "glide_cone";
    case Infeasibility::kOther: return "other";
  }
  return "other";
}

const char* ToString(ProblemKind kind) {
  return kind == ProblemKind::kMinFuel ? "min_fuel" : "min_landing_error";
}

namespace {

using Clock = std::chrono::steady_clock;

bool Finite(const Vec3& v) { return v.allFinite(); }

double ElapsedMs(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Upper thrust bound of eq. 31 (or eq. 28 when eq. 31 is off) at altitude h_up.
double ThrustUpper(const OptimalProblem& p, double h_up) {
  if (!p.enable_altitude_thrust) return p.thrust_max_N;
  return (1.0 - p.nu_D) * p.thrust_max_N * (1.0 - p.beta_per_m * h_up);
}

// Projects a thrust vector into the magnitude ring and tilt cone (for initial guesses only).
Vec3 ProjectThrust(const OptimalProblem& p, Vec3 t, double h_up) {
  const double lo = p.thrust_min_N, hi = std::max(ThrustUpper(p, h_up), lo);
  if (p.enable_tilt) {
    t[0] = std::max(t[0], 0.0);
    const double th = std::hypot(t[1], t[2]);
    const double lim = std::tan(std::min(p.tilt_max_rad, 0.5 * kPi - 1e-3)) * t[0];
    if (th > lim && th > 0.0) {
      t[1] *= lim / th;
      t[2] *= lim / th;
    }
  }
  double n = t.norm();
  if (n < 1e-9) {
    t = Vec3(1.0, 0.0, 0.0);
    n = 1.0;
  }
  return t * (std::clamp(n, lo, hi) / n);
}

// Fills x from node values (r, v, T, m arrays) and tf; derives u and eta.
void FillX(const GuidanceNlp& nlp, const OptimalProblem& p, const std::vector<TrajectoryPoint>& nodes,
           double tf, std::vector<double>& x) {
  const int N = nlp.Nodes();
  x.assign(static_cast<std::size_t>(nlp.N()), 0.0);
  const double h = tf / (N - 1);
  for (int k = 0; k < N; ++k) {
    const TrajectoryPoint& pt = nodes[static_cast<std::size_t>(k)];
    for (int j = 0; j < 3; ++j) {
      x[static_cast<std::size_t>(nlp.R(k, j))] = pt.r_I_m[j];
      x[static_cast<std::size_t>(nlp.V(k, j))] = pt.v_I_mps[j];
      x[static_cast<std::size_t>(nlp.T(k, j))] = pt.thrust_I_N[j];
    }
    x[static_cast<std::size_t>(nlp.Mass(k))] = pt.mass_kg;
    const double over = pt.v_I_mps.norm() - p.v_max_mps;
    x[static_cast<std::size_t>(nlp.Eta(k))] = (p.enable_max_speed && k > 0) ? std::max(over, 0.0) : 0.0;
    // Soft cone: the slack that makes the guess feasible (the bounds clamp it to 0 on a hard cone).
    x[static_cast<std::size_t>(nlp.Sigma(k))] = nlp.SoftGlide() ? std::max(-nlp.GlideRow(pt.r_I_m), 0.0) : 0.0;
  }
  for (int k = 0; k + 1 < N; ++k) {
    const Vec3 u = (nodes[static_cast<std::size_t>(k) + 1].thrust_I_N - nodes[static_cast<std::size_t>(k)].thrust_I_N) / h;
    for (int j = 0; j < 3; ++j) x[static_cast<std::size_t>(nlp.U(k, j))] = u[j];
  }
  x[static_cast<std::size_t>(nlp.Tf())] = tf;
  // Inside the variable bounds (Ipopt pushes further in).
  const auto& lo = nlp.XLower();
  const auto& hi = nlp.XUpper();
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
}

double ColdTf(const OptimalProblem& p, double tf_lb) {
  const double L = (p.rf_I_m - p.r0_I_m).norm();
  const double V = p.enable_max_speed ? p.v_max_mps : std::max(std::sqrt(p.gravity_I_mps2.norm() * L), 1.0);
  const double guess = 2.0 * L / V + 5.0;
  return std::clamp(std::max(guess, 1.5 * tf_lb), p.tf_min_s, p.tf_max_s);
}

// Cubic Hermite from (r0, v0) to (rf, vf), thrust from the required acceleration, mass by trapezoid.
std::vector<TrajectoryPoint> ColdNodes(const OptimalProblem& p, int N, double tf) {
  std::vector<TrajectoryPoint> pts(static_cast<std::size_t>(N));
  const double h = tf / (N - 1);
  double m = p.mass_kg;
  for (int k = 0; k < N; ++k) {
    const double s = static_cast<double>(k) / (N - 1);
    const double s2 = s * s, s3 = s2 * s;
    const Vec3 r = (2 * s3 - 3 * s2 + 1) * p.r0_I_m + (s3 - 2 * s2 + s) * tf * p.v0_I_mps +
                   (-2 * s3 + 3 * s2) * p.rf_I_m + (s3 - s2) * tf * p.vf_I_mps;
    const Vec3 v = ((6 * s2 - 6 * s) * p.r0_I_m + (3 * s2 - 4 * s + 1) * tf * p.v0_I_mps +
                    (-6 * s2 + 6 * s) * p.rf_I_m + (3 * s2 - 2 * s) * tf * p.vf_I_mps) / tf;
    const Vec3 a = ((12 * s - 6) * p.r0_I_m + (6 * s - 4) * tf * p.v0_I_mps + (-12 * s + 6) * p.rf_I_m +
                    (6 * s - 2) * tf * p.vf_I_mps) / (tf * tf);
    TrajectoryPoint& pt = pts[static_cast<std::size_t>(k)];
    pt.t_s = k * h;
    pt.r_I_m = r;
    pt.v_I_mps = v;
    pt.thrust_I_N = k == 0 ? p.thrust0_I_N : ProjectThrust(p, m * (a - p.gravity_I_mps2), r[0]);
    if (k > 0) {
      const double dm = p.alpha_s_per_m * h * 0.5 * (pts[static_cast<std::size_t>(k - 1)].thrust_I_N.norm() + pt.thrust_I_N.norm());
      m = std::max(m - dm, p.mass_dry_kg + 1e-3 * (p.mass_kg - p.mass_dry_kg));
    }
    pt.mass_kg = m;
  }
  if (pts.empty()) return pts;
  pts[0].r_I_m = p.r0_I_m;
  pts[0].v_I_mps = p.v0_I_mps;
  pts[0].mass_kg = p.mass_kg;
  return pts;
}

std::vector<TrajectoryPoint> WarmNodes(const OptimalProblem& p, const Trajectory& w, int N, double& tf) {
  const double t_last = w.points.back().t_s;
  tf = std::clamp(t_last, p.tf_min_s, p.tf_max_s);
  std::vector<TrajectoryPoint> pts(static_cast<std::size_t>(N));
  for (int k = 0; k < N; ++k) {
    const double s = static_cast<double>(k) / (N - 1);
    pts[static_cast<std::size_t>(k)] = Sample(w, s * t_last);
    pts[static_cast<std::size_t>(k)].t_s = s * tf;
  }
  if (pts.empty()) return pts;
  pts[0].r_I_m = p.r0_I_m;
  pts[0].v_I_mps = p.v0_I_mps;
  pts[0].thrust_I_N = p.thrust0_I_N;
  pts[0].mass_kg = p.mass_kg;
  for (auto& pt : pts) pt.mass_kg = std::min(pt.mass_kg, p.mass_kg);
  return pts;
}

// Ipopt's outcome as a SolveStatus. Infeasibility: Ipopt's own declaration (local infeasibility), a
// failed restoration phase, or the iteration cap with the iterate still far from feasible (the
// symptom of an infeasible problem the certificates did not catch): all kInfeasible, so the
// min-landing-error fallback runs instead of depending on the cap.
SolveStatus MapStatus(Ipopt::ApplicationReturnStatus s, bool deadline_hit, double violation) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return SolveStatus::kSuccess;
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Feasible_Point_Found: return SolveStatus::kAcceptable;
    case Ipopt::Infeasible_Problem_Detected: return SolveStatus::kInfeasible;
    case Ipopt::User_Requested_Stop: return deadline_hit ? SolveStatus::kDeadline : SolveStatus::kNumericalFailure;
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return violation < 1e-6 ? SolveStatus::kAcceptable : SolveStatus::kNumericalFailure;
    case Ipopt::Restoration_Failed:
      return violation > 1e-6 ? SolveStatus::kInfeasible : SolveStatus::kNumericalFailure;
    case Ipopt::Maximum_Iterations_Exceeded:
      return violation > 1e-2 ? SolveStatus::kInfeasible : SolveStatus::kNumericalFailure;
    default: return SolveStatus::kNumericalFailure;
  }
}

const char* IpoptStatusText(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "solved";
    case Ipopt::Solved_To_Acceptable_Level: return "solved to acceptable level";
    case Ipopt::Feasible_Point_Found: return "feasible point found";
    case Ipopt::Infeasible_Problem_Detected: return "local infeasibility detected";
    case Ipopt::Restoration_Failed: return "restoration phase failed";
    case Ipopt::Maximum_Iterations_Exceeded: return "iteration limit";
    case Ipopt::User_Requested_Stop: return "stopped (deadline)";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search direction too small";
    default: return "failure";
  }
}

// Upper bound of the thrust over the horizon: the derating (eq. 31) is least at the lowest altitude
// the plan can reach (the glide apex when the cone is on, which also bounds the altitude; else the
// lower of start and target).
double ThrustUpperBound(const OptimalProblem& p) {
  const double h_low = p.enable_glide_slope ? p.glide_apex_I_m[0] : std::min(p.r0_I_m[0], p.rf_I_m[0] - p.r_tol_m);
  return std::max(ThrustUpper(p, h_low), 0.0);
}

// Max over t in [t0, t1] of r0 + v0 t + a t^2 / 2 (sign = +1) or min of it (sign = -1).
double ExtremeOfParabola(double r0, double v0, double a, double t0, double t1, double sign) {
  auto f = [&](double t) { return r0 + v0 * t + 0.5 * a * t * t; };
  double best = sign * std::max(sign * f(t0), sign * f(t1));
  if (a != 0.0) {
    const double ts = -v0 / a;
    if (ts > t0 && ts < t1) best = sign * std::max(sign * best, sign * f(ts));
  }
  return best;
}

// A number with `digits` decimals, for one-line messages.
std::string Num(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

std::string ValidateProblem(const OptimalProblem& p) {
  const double nums[] = {p.alpha_s_per_m, p.mass_kg, p.mass_dry_kg, p.r_tol_m, p.v_tol_mps, p.thrust_min_N,
                         p.thrust_max_N, p.thrust_rate_max_Nps, p.tilt_max_rad, p.beta_per_m, p.nu_D,
                         p.glide_slope_rad, p.v_max_mps, p.lambda1, p.lambda2, p.tf_min_s, p.tf_max_s};
  for (double v : nums) {
    if (!std::isfinite(v)) return "non-finite number";
  }
  if (!Finite(p.gravity_I_mps2) || !Finite(p.r0_I_m) || !Finite(p.v0_I_mps) || !Finite(p.thrust0_I_N) ||
      !Finite(p.rf_I_m) || !Finite(p.vf_I_mps) || !Finite(p.glide_apex_I_m)) {
    return "non-finite vector";
  }
  if (!(p.alpha_s_per_m > 0.0)) return "alpha_s_per_m must be > 0";
  if (!(p.mass_dry_kg > 0.0)) return "mass_dry_kg must be > 0";
  if (p.mass_kg < p.mass_dry_kg) return "mass_kg < mass_dry_kg";
  if (!(p.thrust_max_N > 0.0)) return "thrust_max_N must be > 0";
  if (p.thrust_min_N < 0.0) return "thrust_min_N must be >= 0";
  if (p.thrust_min_N > p.thrust_max_N) return "thrust_min_N > thrust_max_N";
  if (!(p.thrust_reserve_N >= 0.0) || !std::isfinite(p.thrust_reserve_N)) return "thrust_reserve_N must be >= 0";
  if (p.enable_thrust_rate && !(p.thrust_rate_max_Nps > 0.0)) return "thrust_rate_max_Nps must be > 0";
  if (p.enable_tilt && !(p.tilt_max_rad > 0.0 && p.tilt_max_rad <= kPi)) return "tilt_max_rad not in (0, pi]";
  if (p.enable_glide_slope && !(p.glide_slope_rad >= 0.0 && p.glide_slope_rad < 0.5 * kPi)) {
    return "glide_slope_rad not in [0, pi/2)";
  }
  if (p.enable_max_speed && !(p.v_max_mps > 0.0)) return "v_max_mps must be > 0";
  if (p.lambda1 < 0.0 || p.lambda2 < 0.0) return "lambda1, lambda2 must be >= 0";
  if (p.r_tol_m < 0.0 || p.v_tol_mps < 0.0) return "tolerances must be >= 0";
  if (!(p.tf_min_s > 0.0) || !(p.tf_max_s >= p.tf_min_s)) return "need 0 < tf_min_s <= tf_max_s";
  if (p.beta_per_m < 0.0 || p.nu_D < 0.0 || p.nu_D >= 1.0) return "need beta_per_m >= 0, 0 <= nu_D < 1";
  return {};
}

ReachabilityBound BoundReachability(const OptimalProblem& p) {
  ReachabilityBound b;
  // Kinematic: |a| <= T_max/m_dry + |g| overall, |a_h| <= T_max sin(tilt)/m_dry + |g_h| horizontally.
  const Vec3 dr = p.rf_I_m - p.r0_I_m;
  const double a_max = p.thrust_max_N / p.mass_dry_kg + p.gravity_I_mps2.norm();
  auto tmin = [](double dist, double v0, double a) {
    if (dist <= 0.0) return 0.0;
    if (a <= 0.0) return v0 > 0.0 ? dist / v0 : std::numeric_limits<double>::infinity();
    return (-v0 + std::sqrt(v0 * v0 + 2.0 * a * dist)) / a;  // dist = v0 t + a t^2 / 2
  };
  double tf_lb = tmin(dr.norm(), p.v0_I_mps.norm(), a_max);
  if (p.enable_tilt && p.tilt_max_rad < 0.5 * kPi) {
    const double a_h = p.thrust_max_N * std::sin(p.tilt_max_rad) / p.mass_dry_kg +
                       std::hypot(p.gravity_I_mps2[1], p.gravity_I_mps2[2]);
    const double v0_h = std::hypot(p.v0_I_mps[1], p.v0_I_mps[2]);
    tf_lb = std::max(tf_lb, tmin(std::hypot(dr[1], dr[2]), v0_h, a_h));
  }
  b.tf_lower_bound_s = tf_lb;
  // Fuel: |T| >= T_min and |T| = m |a - g| >= m_dry |a - g|, so
  // integral |T| >= max(T_min tf, m_dry |dv - g tf|): convex in tf, minimised by ternary search.
  const Vec3 dv = p.vf_I_mps - p.v0_I_mps;
  auto lb = [&](double tf) {
    return p.alpha_s_per_m * std::max(p.thrust_min_N * tf, p.mass_dry_kg * (dv - p.gravity_I_mps2 * tf).norm());
  };
  double lo = std::max(p.tf_min_s, tf_lb), hi = std::max(lo, p.tf_max_s);
  for (int i = 0; i < 100 && hi - lo > 1e-6; ++i) {
    const double a = lo + (hi - lo) / 3.0, c = hi - (hi - lo) / 3.0;
    if (lb(a) <= lb(c)) hi = c; else lo = a;
  }
  b.fuel_lower_bound_kg = lb(0.5 * (lo + hi));
  return b;
}

double GlideConeMargin(const OptimalProblem& p, const Vec3& r) {
  const Vec3 d = r - p.glide_apex_I_m;
  return d[0] - std::tan(p.glide_slope_rad) * std::hypot(d[1], d[2]);
}

PathMargins CheckBetweenNodes(const OptimalProblem& p, const Trajectory& tr, bool with_cone, int substeps) {
  PathMargins m;
  const auto& P = tr.points;
  if (P.size() < 2 || substeps < 1) return m;
  const double inf = std::numeric_limits<double>::infinity();
  double cone = inf, tilt = inf, speed = inf, thrust = inf, alt = inf;
  const bool cone_on = with_cone && p.enable_glide_slope;
  const bool tilt_on = p.enable_tilt && p.tilt_max_rad < 0.5 * kPi;
  auto check = [&](const Vec3& r, const Vec3& v, const Vec3& T, bool path) {
    // Node 0 is the given state: the cone and altitude margins start after it (rows from node 1 on).
    if (path && cone_on) {
      cone = std::min(cone, GlideConeMargin(p, r));
      alt = std::min(alt, r[0] - p.glide_apex_I_m[0]);
    }
    if (tilt_on) tilt = std::min(tilt, p.tilt_max_rad - std::atan2(std::hypot(T[1], T[2]), T[0]));
    speed = std::min(speed, p.v_max_mps - v.norm());
    const double n = T.norm();
    thrust = std::min({thrust, n - p.thrust_min_N, ThrustUpper(p, r[0]) - n});
  };
  Vec3 r = P.front().r_I_m, v = P.front().v_I_mps;
  double mass = P.front().mass_kg;
  check(r, v, P.front().thrust_I_N, false);
  for (std::size_t k = 0; k + 1 < P.size(); ++k) {
    const TrajectoryPoint& a = P[k];
    const TrajectoryPoint& b = P[k + 1];
    const double dt = (b.t_s - a.t_s) / substeps;
    auto thrust_at = [&](double tau) { return a.thrust_I_N + (tau / (b.t_s - a.t_s)) * (b.thrust_I_N - a.thrust_I_N); };
    // The transcription's RK4 from the node (not from the drifting sub-step state): each interval
    // starts at its node, as the NLP's defects do.
    r = a.r_I_m, v = a.v_I_mps, mass = a.mass_kg;
    for (int i = 0; i < substeps; ++i) {
      const double t = i * dt;
      struct D { Vec3 dr, dv; double dm; };
      auto f = [&](const Vec3& vv, double mm, double tau) {
        const Vec3 T = thrust_at(tau);
        return D{vv, T / mm + p.gravity_I_mps2, -p.alpha_s_per_m * T.norm()};
      };
      const D k1 = f(v, mass, t);
      const D k2 = f(v + 0.5 * dt * k1.dv, mass + 0.5 * dt * k1.dm, t + 0.5 * dt);
      const D k3 = f(v + 0.5 * dt * k2.dv, mass + 0.5 * dt * k2.dm, t + 0.5 * dt);
      const D k4 = f(v + dt * k3.dv, mass + dt * k3.dm, t + dt);
      r += dt / 6.0 * (k1.dr + 2.0 * k2.dr + 2.0 * k3.dr + k4.dr);
      v += dt / 6.0 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
      mass += dt / 6.0 * (k1.dm + 2.0 * k2.dm + 2.0 * k3.dm + k4.dm);
      check(r, v, thrust_at(t + dt), true);
    }
  }
  if (cone_on) m.cone_m = cone, m.altitude_m = alt;
  if (tilt_on) m.tilt_rad = tilt;
  if (p.enable_max_speed) m.speed_mps = speed;
  m.thrust_N = thrust;
  return m;
}

Infeasibility CertifyInfeasible(const OptimalProblem& p, int nodes, bool min_error, bool hard_glide_cone,
                                std::string* why) {
  std::string local;
  std::string& msg = why != nullptr ? *why : local;
  const double g_up = p.gravity_I_mps2[0];  // < 0: Up-East-North
  const double r0 = p.r0_I_m[0], v0 = p.v0_I_mps[0];
  const double r_lo = p.rf_I_m[0] - p.r_tol_m, r_hi = p.rf_I_m[0] + p.r_tol_m;
  const double v_lo = p.vf_I_mps[0] - p.v_tol_mps, v_hi = p.vf_I_mps[0] + p.v_tol_mps;
  const double t_min = p.tf_min_s, t_max = p.tf_max_s;
  // Upward acceleration <= A = T_up_max / m_dry + g_up at all times (m >= m_dry).
  const double t_up = ThrustUpperBound(p);
  const double A = t_up / p.mass_dry_kg + g_up;
  if (A < 0.0) {
    // v(t) <= v0 + A t and r(t) <= r0 + v0 t + A t^2/2: the final box needs v(tf) >= v_lo, r(tf) >= r_lo.
    const double t_v = (v_lo - v0) / A;  // v0 + A t >= v_lo  <=>  t <= t_v
    const double t1 = std::min(t_max, t_v);
    if (t1 < t_min || ExtremeOfParabola(r0, v0, A, t_min, t1, 1.0) < r_lo) {
      msg = std::string("max thrust ") + Num(t_up, 0) + " N below the dry weight " + Num(-g_up * p.mass_dry_kg, 0) + " N: cannot stop at the target";
      return Infeasibility::kThrustBelowWeight;
    }
  } else if (v0 + A * t_max < v_lo) {
    msg = std::string("cannot brake: ") + Num(v_lo - v0, 2) + " m/s upward needed, at most " + Num(A * t_max, 2) + " m/s in tf_max";
    return Infeasibility::kUnreachable;
  }
  // With the tilt limit the upward thrust is >= T_min cos(tilt): upward acceleration >= B.
  if (p.enable_tilt && p.tilt_max_rad < 0.5 * kPi) {
    const double B = p.thrust_min_N * std::cos(p.tilt_max_rad) / p.mass_kg + g_up;
    if (B > 0.0) {
      const double t_v = (v_hi - v0) / B;  // v0 + B t <= v_hi  <=>  t <= t_v
      const double t1 = std::min(t_max, t_v);
      if (t1 < t_min || ExtremeOfParabola(r0, v0, B, t_min, t1, -1.0) > r_hi) {
        msg = std::string("min thrust ") + Num(p.thrust_min_N, 0) + " N (upward part " + Num(p.thrust_min_N * std::cos(p.tilt_max_rad), 0) + " N) above the weight " + Num(-g_up * p.mass_kg, 0) + " N: cannot descend to the target";
        return Infeasibility::kMinThrustAboveWeight;
      }
    }
  }
  // The altitude stays above the glide apex (a bound at every node): a descent must stop above it.
  if (p.enable_glide_slope && v0 < 0.0 && A > 0.0) {
    const double room = r0 - p.glide_apex_I_m[0] + p.r_tol_m;
    const double stop = v0 * v0 / (2.0 * A);
    if (stop > room) {
      msg = std::string("cannot stop the descent above the pad: braking distance ") + Num(stop, 1) + " m > " + Num(room, 1) + " m";
      return Infeasibility::kUnreachable;
    }
  }
  if (min_error) return Infeasibility::kNone;
  const ReachabilityBound rb = BoundReachability(p);
  if (rb.tf_lower_bound_s > t_max) {
    msg = std::string("target out of reach: needs >= ") + Num(rb.tf_lower_bound_s, 1) + " s, tf_max " + Num(t_max, 1) + " s";
    return Infeasibility::kUnreachable;
  }
  const double fuel_avail = p.mass_kg - p.mass_dry_kg;
  if (rb.fuel_lower_bound_kg > fuel_avail) {
    msg = std::string("target out of reach: needs >= ") + Num(rb.fuel_lower_bound_kg, 3) + " kg of fuel, " + Num(fuel_avail, 3) + " kg left";
    return Infeasibility::kUnreachable;
  }
  if (hard_glide_cone && p.enable_glide_slope && nodes >= 2) {
    // Node 1 (at h = tf/(N-1)) lies in the ball r0 + v0 h + g h^2/2 +- (T_up_max/m_dry) h^2/2; if no h
    // in the window brings that ball to the cone, the hard cone rows cannot hold at node 1.
    const double tg = std::tan(p.glide_slope_rad), sg = std::sin(p.glide_slope_rad), cg = std::cos(p.glide_slope_rad);
    auto dist_to_cone = [&](const Vec3& x) {
      const Vec3 d = x - p.glide_apex_I_m;
      const double rho = std::hypot(d[1], d[2]), z = d[0];
      if (z >= tg * rho) return 0.0;
      if (rho * cg + z * sg < 0.0) return std::hypot(rho, z);
      return rho * sg - z * cg;
    };
    bool any = false;
    constexpr int kSamples = 64;
    for (int i = 0; i <= kSamples && !any; ++i) {
      const double h = (t_min + (t_max - t_min) * i / kSamples) / (nodes - 1);
      const Vec3 c = p.r0_I_m + p.v0_I_mps * h + 0.5 * h * h * p.gravity_I_mps2;
      any = dist_to_cone(c) <= 0.5 * h * h * p.thrust_max_N / p.mass_dry_kg + 1e-9;
    }
    if (!any) {
      msg = std::string("start ") + Num(-GlideConeMargin(p, p.r0_I_m), 1) + " m outside the glide cone: no node-1 state can be inside it";
      return Infeasibility::kGlideCone;
    }
  }
  return Infeasibility::kNone;
}

TrajectoryPoint Sample(const Trajectory& tr, double t_s) {
  const auto& P = tr.points;
  if (P.empty()) return {};
  if (!(t_s > P.front().t_s)) return P.front();  // also NaN
  if (t_s >= P.back().t_s) return P.back();
  const auto it = std::upper_bound(P.begin(), P.end(), t_s,
                                   [](double t, const TrajectoryPoint& q) { return t < q.t_s; });
  const TrajectoryPoint& b = *it;
  const TrajectoryPoint& a = *(it - 1);
  const double dt = b.t_s - a.t_s;
  const double w = dt > 0.0 ? (t_s - a.t_s) / dt : 0.0;
  TrajectoryPoint r;
  r.t_s = t_s;
  r.r_I_m = a.r_I_m + w * (b.r_I_m - a.r_I_m);
  r.v_I_mps = a.v_I_mps + w * (b.v_I_mps - a.v_I_mps);
  r.thrust_I_N = a.thrust_I_N + w * (b.thrust_I_N - a.thrust_I_N);
  r.mass_kg = a.mass_kg + w * (b.mass_kg - a.mass_kg);
  return r;
}

Trajectory Shifted(const Trajectory& tr, double dt_s, int nodes) {
  Trajectory out;
  if (tr.points.empty() || nodes < 2) return out;
  const double t0 = std::clamp(dt_s, tr.points.front().t_s, tr.points.back().t_s);
  const double span = tr.points.back().t_s - t0;
  out.points.resize(static_cast<std::size_t>(nodes));
  for (int k = 0; k < nodes; ++k) {
    const double t = t0 + span * k / (nodes - 1);
    TrajectoryPoint p = Sample(tr, t);
    p.t_s = t - t0;
    out.points[static_cast<std::size_t>(k)] = p;
  }
  return out;
}

struct OptimalGuidance::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<GuidanceNlp> nlp;
  // Multipliers of the last successful solve, reusable when the structure is the same.
  bool has_mult = false;
  NlpSignature mult_sig{};
  std::vector<double> z_l, z_u, lambda;
  double cold_mu_init = 0.1;  // Ipopt's default unless overridden
  StageSolverSet kkt;         // stage KKT solvers, storage kept across solves

  struct Run {
    SolveStatus status = SolveStatus::kNumericalFailure;
    int iterations = 0;
    bool restoration = false;
    bool kkt_fallback = false;
    double violation = 0.0;
    Trajectory trajectory;
    double tf_s = 0.0, fuel_kg = 0.0, landing_error_m = std::numeric_limits<double>::quiet_NaN();
    bool soft_glide = false;
    std::string message;
  };

  Run RunOnce(const OptimalProblem& p, ProblemKind kind, const SolverOptions& o, const Trajectory* warm,
              Clock::time_point deadline, bool soft_glide = false) {
    Run run;
    run.soft_glide = soft_glide && kind == ProblemKind::kMinFuel && p.enable_glide_slope;
    nlp->Setup(p, kind, o.nodes, o.min_error_fuel_weight, run.soft_glide);
    const ReachabilityBound rb = BoundReachability(p);
    std::vector<TrajectoryPoint> nodes;
    double tf = 0.0;
    if (warm != nullptr && warm->points.size() >= 2) {
      nodes = WarmNodes(p, *warm, o.nodes, tf);
    } else {
      tf = ColdTf(p, rb.tf_lower_bound_s);
      nodes = ColdNodes(p, o.nodes, tf);
    }
    FillX(*nlp, p, nodes, tf, nlp->x_start);
    const bool use_mult = warm != nullptr && o.warm_start_multipliers && has_mult && mult_sig == nlp->Signature();
    if (use_mult) {
      nlp->z_l_start = z_l;
      nlp->z_u_start = z_u;
      nlp->lambda_start = lambda;
    }
    app->Options()->SetStringValue("warm_start_init_point", use_mult ? "yes" : "no");
    app->Options()->SetNumericValue("mu_init", use_mult ? o.warm_start_mu_init : cold_mu_init);
    app->Options()->SetStringValue("mu_strategy", use_mult && o.warm_start_monotone_mu ? "monotone" : "adaptive");
    nlp->deadline = deadline;
    nlp->use_deadline = true;
    auto optimize = [&] {  // one OptimizeTNLP from the start point above, outputs cleared first
      nlp->deadline_hit = false;
      nlp->restoration = false;
      nlp->solver_return = Ipopt::UNASSIGNED;
      nlp->x_sol.clear();
      return app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
    };
    Ipopt::ApplicationReturnStatus st = Ipopt::Internal_Error;
    if (o.kkt_solver == KktSolver::kStage) {
      kkt.SetLayouts(nlp->KktLayouts());
      kkt.BeginSolve();
      {
        const ScopedMa27Binding bind(kkt);
        st = optimize();
      }
      if (kkt.Unsupported()) {  // a system the stage layout does not describe: redo the solve with MUMPS
        run.message = "stage KKT solver: " + kkt.Error() + "; ";
        run.kkt_fallback = true;
        app->Options()->SetStringValue("linear_solver", "mumps");
        st = optimize();
        app->Options()->SetStringValue("linear_solver", "ma27");
      }
    } else {
      st = optimize();
    }
    Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
    run.iterations = IsValid(stats) ? stats->IterationCount() : 0;
    run.restoration = nlp->restoration;
    if (static_cast<int>(nlp->x_sol.size()) != nlp->N()) {
      run.status = SolveStatus::kNumericalFailure;
      run.message += "ipopt returned status " + std::to_string(static_cast<int>(st)) + " without a point";
      return run;
    }
    run.violation = nlp->MaxScaledViolation(nlp->x_sol.data(), nlp->g_sol.data());
    run.status = MapStatus(st, nlp->deadline_hit, run.violation);
    run.message += std::string("ipopt: ") + IpoptStatusText(st) + " (" + std::to_string(static_cast<int>(st)) + ")";
    const std::vector<double>& x = nlp->x_sol;
    const int N = o.nodes;
    run.tf_s = x[static_cast<std::size_t>(nlp->Tf())];
    run.trajectory.points.resize(static_cast<std::size_t>(N));
    for (int k = 0; k < N; ++k) {
      TrajectoryPoint& pt = run.trajectory.points[static_cast<std::size_t>(k)];
      pt.t_s = run.tf_s * k / (N - 1);
      for (int j = 0; j < 3; ++j) {
        pt.r_I_m[j] = x[static_cast<std::size_t>(nlp->R(k, j))];
        pt.v_I_mps[j] = x[static_cast<std::size_t>(nlp->V(k, j))];
        pt.thrust_I_N[j] = x[static_cast<std::size_t>(nlp->T(k, j))];
      }
      pt.mass_kg = x[static_cast<std::size_t>(nlp->Mass(k))];
    }
    const TrajectoryPoint& last = run.trajectory.points.back();
    run.fuel_kg = p.mass_kg - last.mass_kg;
    run.landing_error_m = std::hypot(last.r_I_m[1] - p.rf_I_m[1], last.r_I_m[2] - p.rf_I_m[2]);
    if (IsFlyable(run.status)) {
      has_mult = true;
      mult_sig = nlp->Signature();
      z_l = nlp->z_l_sol;
      z_u = nlp->z_u_sol;
      lambda = nlp->lambda_sol;
    }
    return run;
  }
};

OptimalGuidance::OptimalGuidance(const SolverOptions& o) : options_(o), impl_(std::make_unique<Impl>()) {
  if (o.nodes < kMinNodes || o.nodes > kMaxNodes) {
    throw std::invalid_argument("SolverOptions.nodes must be in [" + std::to_string(kMinNodes) + ", " +
                                std::to_string(kMaxNodes) + "]");
  }
  if (!(o.deadline_s > 0.0)) throw std::invalid_argument("SolverOptions.deadline_s must be > 0");
  if (o.max_iterations < 1) throw std::invalid_argument("SolverOptions.max_iterations must be >= 1");
  if (!(o.tol > 0.0) || !(o.acceptable_tol >= o.tol)) {
    throw std::invalid_argument("SolverOptions: need 0 < tol <= acceptable_tol");
  }
  if (o.acceptable_iterations < 0) throw std::invalid_argument("SolverOptions.acceptable_iterations < 0");
  if (!(o.min_error_fuel_weight >= 0.0)) throw std::invalid_argument("SolverOptions.min_error_fuel_weight < 0");
  if (!IpoptTaskClockIsMonotonic()) throw std::logic_error("ipopt_task_clock.cpp not linked");
  impl_->app = IpoptApplicationFactory();
  impl_->nlp = new GuidanceNlp();
  auto opts = impl_->app->Options();
  opts->SetIntegerValue("print_level", std::clamp(o.print_level, 0, 12));
  opts->SetStringValue("sb", "yes");
  opts->SetNumericValue("tol", o.tol);
  opts->SetNumericValue("acceptable_tol", o.acceptable_tol);
  opts->SetIntegerValue("acceptable_iter", o.acceptable_iterations > 0 ? o.acceptable_iterations : 1000000);
  opts->SetNumericValue("acceptable_constr_viol_tol", 1e-6);
  opts->SetIntegerValue("max_iter", o.max_iterations);
  opts->SetStringValue("mu_strategy", "adaptive");
  opts->SetStringValue("nlp_scaling_method", "user-scaling");
  opts->SetStringValue("hessian_approximation", "exact");
  if (o.kkt_solver == KktSolver::kStage) {
    InstallStageSolverAsMa27();
    opts->SetStringValue("linear_solver", "ma27");  // the stage solver behind Ipopt's MA27 interface
  } else {
    opts->SetStringValue("linear_solver", "mumps");
  }
  opts->SetNumericValue("warm_start_bound_push", 1e-6);
  // Measured here (guidance_bench): MUMPS's default 1000 % workspace over-allocation costs ~25 % of a
  // solve at this size, and the forced refinement step ~10 % (Ipopt still refines when residuals ask).
  opts->SetIntegerValue("mumps_mem_percent", 10);
  opts->SetIntegerValue("min_refinement_steps", 0);
  opts->SetNumericValue("warm_start_mult_bound_push", 1e-6);
  for (const auto& [name, value] : o.ipopt_options) {
    Ipopt::SmartPtr<const Ipopt::RegisteredOption> reg = impl_->app->RegOptions()->GetOption(name);
    bool ok = IsValid(reg);
    if (ok) {
      char* end = nullptr;
      switch (reg->Type()) {
        case Ipopt::OT_Number: {
          const double v = std::strtod(value.c_str(), &end);
          ok = end != value.c_str() && *end == '\0' && opts->SetNumericValue(name, v);
          break;
        }
        case Ipopt::OT_Integer: {
          const long v = std::strtol(value.c_str(), &end, 10);
          ok = end != value.c_str() && *end == '\0' && opts->SetIntegerValue(name, static_cast<int>(v));
          break;
        }
        default: ok = opts->SetStringValue(name, value); break;
      }
    }
    if (!ok) throw std::invalid_argument("bad Ipopt option " + name + "=" + value);
  }
  if (!opts->GetNumericValue("mu_init", impl_->cold_mu_init, "")) impl_->cold_mu_init = 0.1;
  if (!(o.warm_start_mu_init > 0.0)) throw std::invalid_argument("SolverOptions.warm_start_mu_init must be > 0");
  if (impl_->app->Initialize() != Ipopt::Solve_Succeeded) {
    throw std::invalid_argument("Ipopt initialisation failed");
  }
}

OptimalGuidance::~OptimalGuidance() = default;

SolveResult OptimalGuidance::Solve(const OptimalProblem& problem, const Trajectory* warm_start) {
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.deadline_s));
  return SolveBefore(problem, warm_start, deadline);
}

SolveResult OptimalGuidance::SolveBefore(const OptimalProblem& problem, const Trajectory* warm_start,
                                         Deadline deadline) {
  const Clock::time_point t0 = Clock::now();
  SolveResult res;
  res.kind = problem.kind;
  const std::string invalid = ValidateProblem(problem);
  if (!invalid.empty()) {
    res.status = SolveStatus::kInvalidInput;
    res.message = invalid;
    res.solve_ms = ElapsedMs(t0);
    return res;
  }
  if (problem.thrust_reserve_N > 0.0 && problem.kind == ProblemKind::kMinFuel &&
      problem.thrust_max_N - problem.thrust_reserve_N > problem.thrust_min_N) {
    // The reserved plan first; the whole range when it is not a min-fuel plan (the reserve must never
    // turn a flyable situation into a failed solve or a min-error landing).
    OptimalProblem reserved = problem;
    reserved.thrust_max_N = problem.thrust_max_N - problem.thrust_reserve_N;
    reserved.thrust_reserve_N = 0.0;
    const double t0_N = reserved.thrust0_I_N.norm();
    if (t0_N > reserved.thrust_max_N) reserved.thrust0_I_N *= reserved.thrust_max_N / t0_N;
    SolveResult r = SolveBefore(reserved, warm_start, deadline);
    if (IsFlyable(r) && r.kind == ProblemKind::kMinFuel) {
      r.message = "thrust reserve " + Num(problem.thrust_reserve_N, 1) + " N; " + r.message;
      r.solve_ms = ElapsedMs(t0);
      return r;
    }
    OptimalProblem full = problem;
    full.thrust_reserve_N = 0.0;
    SolveResult f = SolveBefore(full, warm_start, deadline);
    f.iterations += r.iterations;
    f.solves += r.solves;
    f.restoration_phase = f.restoration_phase || r.restoration_phase;
    f.kkt_fallbacks += r.kkt_fallbacks;
    f.message = "thrust reserve dropped (reserved plan: " + std::string(ToString(r.status)) + ", " +
                ToString(r.kind) + "); " + f.message;
    f.solve_ms = ElapsedMs(t0);
    return f;
  }
  const OptimalProblem& p = problem;
  auto declare = [&](Infeasibility why, std::string message) {
    res.status = SolveStatus::kInfeasible;
    res.infeasibility = why;
    res.message = std::move(message);
    res.solve_ms = ElapsedMs(t0);
    return res;
  };
  // Structural infeasibility, decided without Ipopt.
  if (p.thrust_min_N > ThrustUpper(p, std::max(p.rf_I_m[0], p.r0_I_m[0]))) {
    return declare(Infeasibility::kOther, "thrust_min_N above the altitude-derated maximum thrust");
  }
  if (p.enable_glide_slope && p.rf_I_m[0] + p.r_tol_m < p.glide_apex_I_m[0]) {
    return declare(Infeasibility::kGlideCone, "target below the glide-slope apex");
  }
  // Certificates that hold for both kinds (vertical motion only): no landing plan exists at all.
  {
    std::string why;
    const Infeasibility c = CertifyInfeasible(p, options_.nodes, /*min_error=*/true, false, &why);
    if (c != Infeasibility::kNone) return declare(c, why);
  }
  // Min-fuel only: reach of the pad (time window, fuel) and, with a hard cone, node 1 in the cone.
  std::string reach_why;
  const Infeasibility reach = p.kind == ProblemKind::kMinFuel
                                  ? CertifyInfeasible(p, options_.nodes, false, !options_.soft_glide_cone, &reach_why)
                                  : Infeasibility::kNone;
  const ReachabilityBound rb = BoundReachability(p);
  const double fuel_avail = p.mass_kg - p.mass_dry_kg;
  const bool marginal = rb.fuel_lower_bound_kg > 0.5 * fuel_avail;
  // The soft cone from the start when the start is clearly outside (a tracking error of centimetres
  // is not: the hard problem handles it, node 0 has no cone row).
  const double start_cone_margin_m = p.enable_glide_slope ? GlideConeMargin(p, p.r0_I_m) : 0.0;
  const bool start_outside = start_cone_margin_m < -1e-3;
  const bool soft_first = options_.soft_glide_cone && start_cone_margin_m < -0.5;

  std::string prefix;  // why the plan is of this kind (appended to the message)
  auto finish = [&](const Impl::Run& r, ProblemKind kind) {
    res.status = r.status;
    res.kind = kind;
    res.trajectory = r.trajectory;
    res.tf_s = r.tf_s;
    res.fuel_kg = r.fuel_kg;
    res.max_violation = r.violation;
    res.restoration_phase = res.restoration_phase || r.restoration;
    res.kkt_fallbacks += r.kkt_fallback ? 1 : 0;
    res.landing_error_m = r.landing_error_m;
    res.glide_cone_softened = r.soft_glide;
    res.message = prefix + r.message;
    res.infeasibility = r.status == SolveStatus::kInfeasible ? Infeasibility::kOther : Infeasibility::kNone;
  };
  auto run = [&](ProblemKind kind, const Trajectory* warm, bool soft = false) {
    Impl::Run r = impl_->RunOnce(p, kind, options_, warm, deadline, soft);
    res.iterations += r.iterations;
    res.solves += 1;
    return r;
  };

  if (p.kind == ProblemKind::kMinLandingError) {
    finish(run(ProblemKind::kMinLandingError, warm_start), ProblemKind::kMinLandingError);
  } else if (reach != Infeasibility::kNone) {
    if (!options_.auto_min_error || reach != Infeasibility::kUnreachable) {
      return declare(reach, reach_why);
    }
    prefix = reach_why + "; min landing error instead; ";
    finish(run(ProblemKind::kMinLandingError, warm_start), ProblemKind::kMinLandingError);
  } else if (marginal && options_.auto_min_error) {
    // Min-error first: feasible by construction; if it reaches the target, refine to min-fuel from it.
    Impl::Run e = run(ProblemKind::kMinLandingError, warm_start);
    if (IsFlyable(e.status) && e.landing_error_m <= 1.5 * p.r_tol_m + 1e-6) {
      Impl::Run f = run(ProblemKind::kMinFuel, &e.trajectory, start_outside && options_.soft_glide_cone);
      if (IsFlyable(f.status)) {
        finish(f, ProblemKind::kMinFuel);
      } else {
        finish(e, ProblemKind::kMinLandingError);
      }
    } else {
      finish(e, ProblemKind::kMinLandingError);
    }
  } else {
    Impl::Run f = run(ProblemKind::kMinFuel, warm_start, soft_first);
    if (warm_start != nullptr && !IsFlyable(f.status) && f.status != SolveStatus::kDeadline &&
        Clock::now() < deadline) {
      f = run(ProblemKind::kMinFuel, nullptr, soft_first);  // a poor warm start: retry from the cold guess
    }
    if (f.status == SolveStatus::kInfeasible && !f.soft_glide && start_outside && options_.soft_glide_cone &&
        Clock::now() < deadline) {
      f = run(ProblemKind::kMinFuel, nullptr, true);  // the hard cone was the obstacle: soften it
    }
    if (f.status == SolveStatus::kInfeasible && options_.auto_min_error && Clock::now() < deadline) {
      prefix = "min fuel infeasible (" + f.message + "); min landing error instead; ";
      finish(run(ProblemKind::kMinLandingError, nullptr), ProblemKind::kMinLandingError);
    } else {
      finish(f, ProblemKind::kMinFuel);
    }
  }
  if (res.trajectory.points.size() >= 2) {
    const PathMargins m = CheckBetweenNodes(p, res.trajectory, res.kind == ProblemKind::kMinFuel);
    res.worst_cone_margin_m = m.cone_m;
    res.worst_tilt_margin_rad = m.tilt_rad;
    res.worst_speed_margin_mps = m.speed_mps;
    res.worst_thrust_margin_N = m.thrust_N;
    res.worst_altitude_margin_m = m.altitude_m;
    if (res.glide_cone_softened) {
      // Why, and what it cost: how far outside the start was and when the plan is inside again.
      double inside_from_s = 0.0;
      for (const TrajectoryPoint& q : res.trajectory.points) {
        if (GlideConeMargin(p, q.r_I_m) < -0.01) inside_from_s = q.t_s;
      }
      res.message = std::string("glide cone soft (start ") + Num(-start_cone_margin_m, 2) + " m outside; inside from t = " + Num(inside_from_s, 2) + " s); " + res.message;
    }
  }
  res.solve_ms = ElapsedMs(t0);
  return res;
}

DerivativeCheckReport OptimalGuidance::CheckDerivatives(const OptimalProblem& p, ProblemKind kind,
                                                        const Trajectory* at, bool second_order,
                                                        double perturbation) {
  DerivativeCheckReport rep;
  if (!ValidateProblem(p).empty()) return rep;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  std::ostringstream log;
  Ipopt::SmartPtr<Ipopt::Journal> j = app->Jnlst()->GetJournal("console");
  if (IsValid(j)) j->SetAllPrintLevels(Ipopt::J_NONE);
  auto* sj = new Ipopt::StreamJournal("capture", Ipopt::J_WARNING);
  sj->SetOutputStream(&log);
  app->Jnlst()->AddJournal(Ipopt::SmartPtr<Ipopt::Journal>(sj));
  auto opts = app->Options();
  opts->SetIntegerValue("print_level", 0);
  opts->SetStringValue("sb", "yes");
  opts->SetStringValue("derivative_test", second_order ? "second-order" : "first-order");
  opts->SetNumericValue("derivative_test_perturbation", perturbation);
  opts->SetNumericValue("derivative_test_tol", 1e-4);
  opts->SetIntegerValue("max_iter", 0);
  opts->SetStringValue("linear_solver", "mumps");  // no stage binding here: the checker only needs a start
  opts->SetStringValue("nlp_scaling_method", "user-scaling");
  if (app->Initialize() != Ipopt::Solve_Succeeded) return rep;
  Ipopt::SmartPtr<GuidanceNlp> nlp = new GuidanceNlp();
  nlp->Setup(p, kind, options_.nodes, options_.min_error_fuel_weight);
  std::vector<TrajectoryPoint> nodes;
  double tf = 0.0;
  if (at != nullptr && at->points.size() >= 2) {
    nodes = WarmNodes(p, *at, options_.nodes, tf);
  } else {
    tf = ColdTf(p, BoundReachability(p).tf_lower_bound_s);
    nodes = ColdNodes(p, options_.nodes, tf);
  }
  FillX(*nlp, p, nodes, tf, nlp->x_start);
  nlp->use_deadline = false;
  app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  rep.ran = true;
  rep.log = log.str();
  const auto pos = rep.log.find("Derivative checker detected");
  if (rep.log.find("No errors detected by derivative checker") != std::string::npos) {
    rep.errors = 0;
  } else if (pos != std::string::npos) {
    rep.errors = std::atoi(rep.log.c_str() + pos + std::string("Derivative checker detected").size());
  }
  return rep;
}

}  // namespace fsvf::guidance
