#pragma once
// The transcribed NLP (internal to fsvf_optimal_guidance): variables, constraints, exact sparse
// derivatives and physical scaling, as an Ipopt TNLP. Structure is built once per Setup (allocates);
// the eval_* callbacks do not allocate.
#include <chrono>
#include <cstdint>
#include <vector>

#include <coin/IpTNLP.hpp>

#include "flight_sw/guidance/optimal/optimal_guidance.hpp"
#include "flight_sw/guidance/optimal/stage_kkt_solver.hpp"

namespace fsvf::guidance {

/// Everything that changes the NLP's structure: multipliers are reusable only when it is equal.
struct NlpSignature {
  int nodes = 0;
  ProblemKind kind = ProblemKind::kMinFuel;
  std::uint32_t flags = 0;
  int n = 0;
  int m = 0;
  bool operator==(const NlpSignature&) const = default;
};

class GuidanceNlp : public Ipopt::TNLP {
 public:
  static constexpr int kNodeVars = 12;  // r(3) v(3) m T(3) eta sigma (glide-cone slack)

  /// Builds indices, bounds, scaling and derivative structure for `kind`. x0 must have size N().
  /// soft_glide: the glide-cone rows get a slack sigma_k >= 0 [m^2] with an exact L1 penalty (else
  /// sigma is fixed to 0, which Ipopt removes: the hard problem's KKT system is unchanged).
  void Setup(const OptimalProblem& p, ProblemKind kind, int nodes, double min_error_fuel_weight,
             bool soft_glide = false);
  [[nodiscard]] int N() const { return n_; }
  [[nodiscard]] int M() const { return m_; }
  [[nodiscard]] const NlpSignature& Signature() const { return sig_; }

  // Variable indices.
  [[nodiscard]] int R(int k, int j) const { return kNodeVars * k + j; }
  [[nodiscard]] int V(int k, int j) const { return kNodeVars * k + 3 + j; }
  [[nodiscard]] int Mass(int k) const { return kNodeVars * k + 6; }
  [[nodiscard]] int T(int k, int j) const { return kNodeVars * k + 7 + j; }
  [[nodiscard]] int Eta(int k) const { return kNodeVars * k + 10; }
  [[nodiscard]] int Sigma(int k) const { return kNodeVars * k + 11; }
  [[nodiscard]] bool SoftGlide() const { return soft_glide_; }
  /// Glide-cone row value (r_up - a_up)^2 - tan^2(gamma) |r_h - a_h|^2 at position r [m^2].
  [[nodiscard]] double GlideRow(const Vec3& r_I_m) const;
  [[nodiscard]] int U(int k, int j) const { return kNodeVars * nodes_ + 3 * k + j; }
  [[nodiscard]] int Tf() const { return kNodeVars * nodes_ + 3 * (nodes_ - 1); }
  [[nodiscard]] int Nodes() const { return nodes_; }

  /// Stages of Ipopt's augmented systems for StageKktSolver: [0] the problem, [1] Ipopt's restoration
  /// problem. Stage k holds node k's free variables, U(k) and the duals of the defects ending at node
  /// k; t_f is the arrow row. Mirrors Ipopt's ordering: free variables (lb != ub), slacks, equality
  /// duals, inequality duals; restoration appends n_c, p_c, n_d, p_d to the variables.
  [[nodiscard]] std::vector<KktLayout> KktLayouts() const;

  [[nodiscard]] const std::vector<double>& XLower() const { return x_l_; }
  [[nodiscard]] const std::vector<double>& XUpper() const { return x_u_; }

  /// Start point (and optionally multipliers, sized N, N, M) for the next OptimizeTNLP.
  std::vector<double> x_start;
  std::vector<double> z_l_start, z_u_start, lambda_start;

  /// Deadline for intermediate_callback (steady clock).
  std::chrono::steady_clock::time_point deadline;
  bool use_deadline = true;

  // Outputs of the last OptimizeTNLP.
  std::vector<double> x_sol, z_l_sol, z_u_sol, lambda_sol, g_sol;
  Ipopt::SolverReturn solver_return = Ipopt::UNASSIGNED;
  bool deadline_hit = false;
  bool restoration = false;
  int last_iter = 0;
  double obj_sol = 0.0;

  /// Largest violation of the scaled constraints and bounds at x (uses g if given).
  [[nodiscard]] double MaxScaledViolation(const double* x, const double* g) const;
  /// Constraint values at x (size M()).
  void EvalConstraints(const double* x, double* g) const;

  // Ipopt::TNLP
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override;
  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index n,
                              Ipopt::Number* x_scaling, bool& use_g_scaling, Ipopt::Index m,
                              Ipopt::Number* g_scaling) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu,
                             Ipopt::Number d_norm, Ipopt::Number regularization_size,
                             Ipopt::Number alpha_du, Ipopt::Number alpha_pr, Ipopt::Index ls_trials,
                             const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda, Ipopt::Number obj_value,
                         const Ipopt::IpoptData* ip_data, Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  enum class RowKind : std::uint8_t { kThrustLow, kThrustUp, kTilt, kGlide, kSpeed, kRate };
  struct PathRow {
    RowKind kind;
    int k;  // node (or interval for kRate)
  };

  template <class Emit>
  void WalkJacobian(const double* x, Emit&& emit) const;
  template <class Emit>
  void WalkHessian(const double* x, double obj_factor, const double* lambda, Emit&& emit) const;
  double Objective(const double* x) const;

  OptimalProblem p_{};
  ProblemKind kind_ = ProblemKind::kMinFuel;
  int nodes_ = 0;
  int n_ = 0;
  int m_ = 0;
  int n_dyn_rows_ = 0;
  NlpSignature sig_{};
  NlpSignature structure_sig_{};  // signature the derivative structure below was built for
  bool structure_valid_ = false;
  double inv_intervals_ = 0.0;  // h = tf * inv_intervals_
  double tan2_tilt_ = 0.0, tan2_glide_ = 0.0;
  double thrust_up_c0_ = 0.0;   // (1 - nu_D) T_max when altitude thrust is on, else T_max
  double beta_ = 0.0;           // 0 when altitude thrust is off
  bool drop_final_glide_ = false;
  bool soft_glide_ = false;
  bool thrust0_free_ = false;
  double glide_weight_ = 0.0;   // L1 penalty per m^2 of glide-cone slack (cost units)
  double eps2_ = 0.0;           // |T| = sqrt(T.T + eps2) keeps the RK4 stages smooth
  double fuel_weight_ = 1.0;    // weight of the eq. 19 cost (1 for min-fuel, small for min-error)
  double err_weight_ = 0.0;     // weight of the squared horizontal miss (min-error)
  double obj_scaling_ = 1.0;

  std::vector<PathRow> path_rows_;
  std::vector<double> x_l_, x_u_, g_l_, g_u_, x_scale_, g_scale_;
  // Derivative structure: emission e of a walk lands in slot[e] (duplicates merged).
  std::vector<int> jac_slot_, jac_row_, jac_col_;
  std::vector<int> hess_slot_, hess_row_, hess_col_;
};

}  // namespace fsvf::guidance
