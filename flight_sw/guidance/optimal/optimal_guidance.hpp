#pragma once
#include <chrono>
// Optimal guidance: the 3-DoF free-final-time minimum-fuel problem (reference Problem 1, eq. 19-31) and
// its minimum-landing-error variant (eq. 32), transcribed with explicit RK4 defects and solved by Ipopt.
//
// Frames and units: everything SI, inertial Up-East-North (x = Up). Thrust is a state, its rate the
// control. Ipopt's KKT systems go to StageKktSolver (stage_kkt_solver.hpp), MUMPS being the fallback;
// keep one solve at a time per process (MUMPS in Ipopt 3.11 is not thread-safe). Solve never throws:
// every outcome is a SolveStatus. See docs/guidance.md.
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/math/types.hpp"

namespace fsvf::guidance {

enum class SolveStatus { kSuccess, kAcceptable, kInfeasible, kDeadline, kNumericalFailure, kInvalidInput };
/// The one definition of a usable solve: converged, or stopped at an acceptable point.
[[nodiscard]] constexpr bool IsFlyable(SolveStatus status) {
  return status == SolveStatus::kSuccess || status == SolveStatus::kAcceptable;
}
enum class ProblemKind { kMinFuel, kMinLandingError };  // eq. 19-31 / eq. 32
/// Why a solve is kInfeasible (kNone for every other status). Decided by cheap certificates before the
/// solve where possible, else from Ipopt's infeasibility statuses (kOther).
enum class Infeasibility {
  kNone,
  kThrustBelowWeight,     ///< T_max (derated) < m_dry |g| over the horizon: cannot hover or brake
  kMinThrustAboveWeight,  ///< T_min > m0 |g|: cannot descend / stop climbing
  kUnreachable,           ///< fuel, time window or kinematic reach rules the target out
  kGlideCone,             ///< the current state is outside the glide cone and cannot get inside it
  kOther,                 ///< Ipopt declared it infeasible (local infeasibility, restoration failure)
};

const char* ToString(SolveStatus status);  // "success", "acceptable", "infeasible", ...
const char* ToString(ProblemKind kind);    // "min_fuel", "min_landing_error"
/// "none", "thrust_below_weight", "min_thrust_above_weight", "unreachable", "glide_cone", "other"
const char* ToString(Infeasibility why);

struct OptimalProblem {
  Vec3 gravity_I_mps2{-9.80665, 0.0, 0.0};
  double alpha_s_per_m = 0.0;        ///< m_dot = -alpha |T| (eq. 23)
  double mass_kg = 0.0;              ///< m0, current mass
  double mass_dry_kg = 0.0;          ///< m >= m_dry (eq. 10)
  Vec3 r0_I_m = Vec3::Zero();
  Vec3 v0_I_mps = Vec3::Zero();
  Vec3 thrust0_I_N = Vec3::Zero();   ///< current thrust vector (a state)
  /// Node 0's thrust free (within the ring and tilt cone) instead of fixed to thrust0_I_N: for planning
  /// from rest and comparison with convex optima. Flight keeps it fixed (the engine cannot jump).
  bool thrust0_free = false;
  Vec3 rf_I_m = Vec3::Zero();        ///< target position
  Vec3 vf_I_mps = Vec3::Zero();      ///< target velocity
  double r_tol_m = 0.1;              ///< final position tolerance, per axis (eq. 20-22)
  double v_tol_mps = 0.05;           ///< final velocity tolerance, per axis
  double thrust_min_N = 0.0;         ///< eq. 28
  double thrust_max_N = 0.0;
  /// Min-fuel only: first plan with thrust_max_N - thrust_reserve_N (a margin kept for a thrust loss
  /// the plan could not otherwise brake); if that plan is not a flyable min-fuel plan, the whole range
  /// is used. 0: off. Ignored when it would leave no range above thrust_min_N.
  double thrust_reserve_N = 0.0;
  double thrust_rate_max_Nps = 0.0;  ///< eq. 29, on |dT/dt|
  double tilt_max_rad = 0.0;         ///< eq. 30, angle of T from Up
  double beta_per_m = 0.0;           ///< eq. 31: |T| <= (1 - nu_D) T_max (1 - beta h_up)
  double nu_D = 0.0;
  Vec3 glide_apex_I_m = Vec3::Zero();  ///< eq. 25: the pad the cone starts from
  double glide_slope_rad = 0.0;        ///< half-angle from the horizontal
  double v_max_mps = 0.0;              ///< eq. 26-27 (soft): |v| <= v_max + eta, eta >= 0
  double lambda1 = 0.0;                ///< weight of |Tdot|^2 in eq. 19 [s^2/N]
  double lambda2 = 0.0;                ///< weight of eta^2 in eq. 19 [N s^2/m^2]
  double tf_min_s = 5.0;
  double tf_max_s = 120.0;
  bool enable_glide_slope = true;
  bool enable_max_speed = true;
  bool enable_tilt = true;
  bool enable_thrust_rate = true;
  bool enable_altitude_thrust = true;
  ProblemKind kind = ProblemKind::kMinFuel;  ///< requested; the solver may switch (auto_min_error)
};

enum class KktSolver {
  kStage,  ///< structure-exploiting block-tridiagonal solver (stage_kkt_solver.hpp), MUMPS as fallback
  kMumps,  ///< Ipopt's MUMPS
};

/// The grid sizes the solver takes: its constructor refuses others, and every parser of `nodes`
/// (mission, problem file, bench) checks against these, so a bad value is bad input (exit 2 with its
/// position), not a solver fault at start-up.
inline constexpr int kMinNodes = 3;
inline constexpr int kMaxNodes = 400;

struct SolverOptions {
  int nodes = 30;               ///< grid nodes in [kMinNodes, kMaxNodes]; intervals = nodes - 1
  KktSolver kkt_solver = KktSolver::kStage;  ///< linear solver of Ipopt's augmented system
  double deadline_s = 0.5;      ///< wall-clock limit of one Solve (checked once per Ipopt iteration)
  int max_iterations = 200;
  /// A start outside the glide cone (late retarget, low transfer, fast descent) makes the hard cone
  /// infeasible: solve min-fuel with the cone as a soft constraint (exact L1 penalty) instead of
  /// falling back to min-landing-error. Off: such a start is declared kInfeasible/kGlideCone.
  bool soft_glide_cone = true;
  double tol = 1e-6;            ///< Ipopt tol (scaled problem)
  double acceptable_tol = 1e-4;
  /// Stop as "acceptable" after this many consecutive iterates within acceptable_tol (and unscaled
  /// constraint violation <= 1e-6): saves the last 2-3 iterations (measured: 16 -> 14 cold, 11 -> 8
  /// warm). 0 turns it off (Ipopt's own default is 15).
  int acceptable_iterations = 2;
  bool auto_min_error = true;   ///< switch to kMinLandingError when the target is out of reach
  int print_level = 0;          ///< Ipopt print level (0 = silent)
  bool warm_start_multipliers = true;  ///< reuse the previous solve's multipliers when warm-starting
  double warm_start_mu_init = 1e-8;    ///< initial barrier parameter of a warm start with multipliers
  bool warm_start_monotone_mu = true;  ///< warm starts with multipliers use the monotone mu strategy
  double min_error_fuel_weight = 1e-3;  ///< fuel term kept in the eq. 32 cost (relative) for uniqueness
  /// Expert overrides of Ipopt options, applied last ("name", "value"): the value's type is taken from
  /// Ipopt's option registry (e.g. {"mu_oracle", "probing"}, {"mu_init", "1e-3"}).
  std::vector<std::pair<std::string, std::string>> ipopt_options;
};

struct TrajectoryPoint {
  double t_s = 0.0;  ///< since plan start
  Vec3 r_I_m = Vec3::Zero();
  Vec3 v_I_mps = Vec3::Zero();
  Vec3 thrust_I_N = Vec3::Zero();
  double mass_kg = 0.0;
};
/// Node values, increasing t_s, first at 0. Between nodes the thrust is linear (constant rate).
struct Trajectory {
  std::vector<TrajectoryPoint> points;
};

struct SolveResult {
  SolveStatus status = SolveStatus::kInvalidInput;
  Infeasibility infeasibility = Infeasibility::kNone;  ///< set whenever status == kInfeasible
  ProblemKind kind = ProblemKind::kMinFuel;  ///< kind actually solved
  Trajectory trajectory;                     ///< empty unless a solve ran
  double tf_s = 0.0;
  double fuel_kg = 0.0;                      ///< m0 - m(tf)
  int iterations = 0;                        ///< Ipopt iterations, all solves of this call
  double solve_ms = 0.0;                     ///< wall time of the whole call
  double max_violation = 0.0;                ///< largest scaled constraint/bound violation (dimensionless)
  bool restoration_phase = false;            ///< Ipopt entered restoration (a symptom to log)
  int kkt_fallbacks = 0;                     ///< solves the stage KKT solver handed to MUMPS
  int solves = 0;                            ///< Ipopt solves run (0: decided by pre-checks)
  /// Horizontal distance of the plan's r(tf) (last node) to the target, for every kind; NaN (absent)
  /// when there is no trajectory.
  double landing_error_m = std::numeric_limits<double>::quiet_NaN();
  bool glide_cone_softened = false;          ///< solved with the soft cone (start outside it); see message
  /// Worst margin of each path constraint along the plan re-integrated between nodes (10 RK4 sub-steps
  /// per interval, the plan's dynamics and linear thrust); negative = violated. NaN when the
  /// constraint is off (or not part of the solved kind) or there is no trajectory.
  double worst_cone_margin_m = std::numeric_limits<double>::quiet_NaN();   ///< (r_up-a_up) - tan(gs)|r_h-a_h|
  double worst_tilt_margin_rad = std::numeric_limits<double>::quiet_NaN(); ///< tilt_max - tilt(T)
  double worst_speed_margin_mps = std::numeric_limits<double>::quiet_NaN();  ///< v_max - |v| (soft limit)
  double worst_thrust_margin_N = std::numeric_limits<double>::quiet_NaN();   ///< min(|T|-T_min, T_up(h)-|T|)
  double worst_altitude_margin_m = std::numeric_limits<double>::quiet_NaN(); ///< r_up - glide apex altitude
  std::string message;                       ///< short reason (pre-check, Ipopt status); one line
};

/// A result the flight software may fly: a flyable status and at least two points to interpolate.
[[nodiscard]] inline bool IsFlyable(const SolveResult& result) {
  return IsFlyable(result.status) && result.trajectory.points.size() >= 2;
}

/// Result of Ipopt's finite-difference derivative checker at a given point.
struct DerivativeCheckReport {
  bool ran = false;
  int errors = -1;    ///< number of entries flagged by the checker
  std::string log;    ///< the checker's output
};

class GuidanceNlp;  // Ipopt TNLP (internal)

class OptimalGuidance {
 public:
  explicit OptimalGuidance(const SolverOptions& options);  // throws std::invalid_argument
  ~OptimalGuidance();
  OptimalGuidance(const OptimalGuidance&) = delete;
  OptimalGuidance& operator=(const OptimalGuidance&) = delete;

  /// Plans from the problem's initial state. warm_start: a previous plan, already shifted to start now.
  [[nodiscard]] SolveResult Solve(const OptimalProblem& problem, const Trajectory* warm_start = nullptr);

  /// Runs Ipopt's derivative checker (first and, if asked, second order) at the start point built from
  /// `at` (or the cold initial guess). For tests.
  [[nodiscard]] DerivativeCheckReport CheckDerivatives(const OptimalProblem& problem, ProblemKind kind,
                                                       const Trajectory* at, bool second_order,
                                                       double perturbation = 1e-6);

  [[nodiscard]] const SolverOptions& Options() const { return options_; }

 private:
  struct Impl;
  using Deadline = std::chrono::steady_clock::time_point;
  // One Solve: the reserve pass and the full-range pass share the call's deadline.
  [[nodiscard]] SolveResult SolveBefore(const OptimalProblem& problem, const Trajectory* warm_start,
                                        Deadline deadline);
  SolverOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// Lower bound on the fuel [kg] needed to reach the target (any time in [tf_min, tf_max]), and the
/// kinematic lower bound on the flight time; cheap (no NLP). Used to decide reachability.
struct ReachabilityBound {
  double fuel_lower_bound_kg = 0.0;
  double tf_lower_bound_s = 0.0;
};
[[nodiscard]] ReachabilityBound BoundReachability(const OptimalProblem& problem);

/// Worst path-constraint margins of a plan re-integrated between its nodes (fields as in SolveResult).
struct PathMargins {
  double cone_m = std::numeric_limits<double>::quiet_NaN();
  double tilt_rad = std::numeric_limits<double>::quiet_NaN();
  double speed_mps = std::numeric_limits<double>::quiet_NaN();
  double thrust_N = std::numeric_limits<double>::quiet_NaN();
  double altitude_m = std::numeric_limits<double>::quiet_NaN();
};
/// Integrates r, v, m from the first node with classical RK4, `substeps` per interval, thrust linear
/// between nodes (the transcription's dynamics), and takes each margin's minimum over every sub-step.
/// with_cone = false leaves the cone and altitude margins NaN (min-landing-error has no cone rows).
[[nodiscard]] PathMargins CheckBetweenNodes(const OptimalProblem& problem, const Trajectory& trajectory,
                                            bool with_cone = true, int substeps = 10);

/// Cheap infeasibility certificates (no NLP), in this order: thrust below weight (the upward velocity
/// change the target needs exceeds what T_max / m_dry - |g| allows in [tf_min, tf_max]), minimum
/// thrust above weight (with the tilt limit, the upward thrust >= T_min cos(tilt) > m0 |g|), braking
/// distance above the glide apex, time window and fuel (BoundReachability), and, only when
/// hard_glide_cone, a start no node 1 can bring inside the cone. kNone if none fires; `why` gets the
/// one-line reason. min_error: the horizontal target is free (no fuel/time reach to the pad).
[[nodiscard]] Infeasibility CertifyInfeasible(const OptimalProblem& problem, int nodes, bool min_error,
                                              bool hard_glide_cone, std::string* why);
/// Signed distance-like cone margin (r_up - a_up) - tan(gs) |r_h - a_h| [m] of a position.
[[nodiscard]] double GlideConeMargin(const OptimalProblem& problem, const Vec3& r_I_m);

/// Empty string if the problem is valid, else the reason.
[[nodiscard]] std::string ValidateProblem(const OptimalProblem& problem);

/// Linear interpolation of a trajectory at t_s since plan start (clamped to the ends).
[[nodiscard]] TrajectoryPoint Sample(const Trajectory& trajectory, double t_s);
/// A previous plan shifted by dt_s (elapsed part dropped), re-gridded to `nodes` uniform nodes.
[[nodiscard]] Trajectory Shifted(const Trajectory& trajectory, double dt_s, int nodes);

}  // namespace fsvf::guidance
