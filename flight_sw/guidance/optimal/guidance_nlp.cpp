#include "flight_sw/guidance/optimal/guidance_nlp.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "flight_sw/guidance/optimal/jet.hpp"

namespace fsvf::guidance {
namespace {

constexpr double kInf = 1e19;  // Ipopt's default nlp_{lower,upper}_bound_inf
constexpr std::size_t kZ = 8;  // per-interval nonlinear inputs: m, T(3), u(3), tf

struct IntervalData {
  double inv_intervals;
  double alpha;
  double eps2;
  Vec3 g;
};

// Nonlinear part of the RK4 step of r' = v, v' = T/m + g, m' = -alpha |T|, T' = u (u constant over the
// interval), in closed form: T is exactly linear, the mass stages do not depend on m, r enters linearly.
//   r+ = r + h v + Q_r,   v+ = v + Q_v,   m+ = m + Q_m,   T+ = T + Q_T.
template <class S>
void IntervalQ(const S& m, const S* T, const S* u, const S& tf, const IntervalData& d, S* Q) {
  const S h = d.inv_intervals * tf;
  const S hh = 0.5 * h;
  S th[3], t1[3];
  for (int j = 0; j < 3; ++j) {
    th[j] = T[j] + hh * u[j];
    t1[j] = T[j] + h * u[j];
  }
  using ad::Inv;
  using ad::Sqrt;
  const S n0 = Sqrt(d.eps2 + (T[0] * T[0] + T[1] * T[1] + T[2] * T[2]));
  const S nh = Sqrt(d.eps2 + (th[0] * th[0] + th[1] * th[1] + th[2] * th[2]));
  const S n1 = Sqrt(d.eps2 + (t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]));
  const S i1 = Inv(m);
  const S i2 = Inv(m - (0.5 * d.alpha) * (h * n0));
  const S i3 = Inv(m - (0.5 * d.alpha) * (h * nh));
  const S i4 = Inv(m - d.alpha * (h * nh));
  const S h2_6 = (1.0 / 6.0) * (h * h);
  const S h_6 = (1.0 / 6.0) * h;
  for (int j = 0; j < 3; ++j) {
    const S k1 = d.g[j] + T[j] * i1;
    const S k2 = d.g[j] + th[j] * i2;
    const S k3 = d.g[j] + th[j] * i3;
    const S k4 = d.g[j] + t1[j] * i4;
    Q[j] = h2_6 * (k1 + k2 + k3);
    Q[3 + j] = h_6 * (k1 + 2.0 * (k2 + k3) + k4);
    Q[7 + j] = h * u[j];
  }
  Q[6] = (-d.alpha) * (h_6 * (n0 + 4.0 * nh + n1));
}

template <class J>
void IntervalJets(const double* x, const GuidanceNlp& nlp, int k, const IntervalData& d, J* Q) {
  J m = J::Var(x[nlp.Mass(k)], 0);
  J T[3], u[3];
  for (int j = 0; j < 3; ++j) {
    T[j] = J::Var(x[nlp.T(k, j)], 1 + static_cast<std::size_t>(j));
    u[j] = J::Var(x[nlp.U(k, j)], 4 + static_cast<std::size_t>(j));
  }
  J tf = J::Var(x[nlp.Tf()], 7);
  IntervalQ(m, T, u, tf, d, Q);
}

// Collects (row, col) pairs in emission order and merges duplicates into slots.
class StructureBuilder {
 public:
  explicit StructureBuilder(bool symmetric) : symmetric_(symmetric) {}
  void operator()(int i, int j, double /*value*/) {
    if (symmetric_ && j > i) std::swap(i, j);
    const auto key = std::make_pair(i, j);
    auto it = index_.find(key);
    int slot;
    if (it == index_.end()) {
      slot = static_cast<int>(rows_.size());
      index_.emplace(key, slot);
      rows_.push_back(i);
      cols_.push_back(j);
    } else {
      slot = it->second;
    }
    slots_.push_back(slot);
  }
  void Move(std::vector<int>& slots, std::vector<int>& rows, std::vector<int>& cols) {
    slots = std::move(slots_);
    rows = std::move(rows_);
    cols = std::move(cols_);
  }

 private:
  bool symmetric_;
  std::map<std::pair<int, int>, int> index_;
  std::vector<int> slots_, rows_, cols_;
};

// Accumulates values into merged slots; no allocation.
class ValueSink {
 public:
  ValueSink(const std::vector<int>& slots, double* values) : slots_(slots), values_(values) {}
  void operator()(int /*i*/, int /*j*/, double v) { values_[slots_[static_cast<std::size_t>(e_++)]] += v; }

 private:
  const std::vector<int>& slots_;
  double* values_;
  int e_ = 0;
};

}  // namespace

double GuidanceNlp::GlideRow(const Vec3& r) const {
  const Vec3 d = r - p_.glide_apex_I_m;
  return d[0] * d[0] - tan2_glide_ * (d[1] * d[1] + d[2] * d[2]);
}

void GuidanceNlp::Setup(const OptimalProblem& p, ProblemKind kind, int nodes, double min_error_fuel_weight,
                        bool soft_glide) {
  p_ = p;
  kind_ = kind;
  nodes_ = nodes;
  const int nk = nodes - 1;
  inv_intervals_ = 1.0 / static_cast<double>(nk);
  n_ = kNodeVars * nodes + 3 * nk + 1;
  const bool min_err = kind == ProblemKind::kMinLandingError;
  const bool glide = p.enable_glide_slope && !min_err;
  soft_glide_ = glide && soft_glide;
  thrust0_free_ = p.thrust0_free;
  const bool tilt = p.enable_tilt && p.tilt_max_rad < 0.5 * kPi - 1e-6;
  tan2_tilt_ = tilt ? std::pow(std::tan(p.tilt_max_rad), 2) : 0.0;
  tan2_glide_ = glide ? std::pow(std::tan(p.glide_slope_rad), 2) : 0.0;
  thrust_up_c0_ = p.enable_altitude_thrust ? (1.0 - p.nu_D) * p.thrust_max_N : p.thrust_max_N;
  beta_ = p.enable_altitude_thrust ? p.beta_per_m : 0.0;
  eps2_ = std::pow(1e-6 * p.thrust_max_N, 2);
  // Drop the glide-slope row where the target sits on the apex (zero gradient there).
  const Vec3 d_apex = p.rf_I_m - p.glide_apex_I_m;
  drop_final_glide_ = d_apex.norm() <= std::max(p.r_tol_m, 1e-3);

  // Rows: dynamics, then path constraints node by node.
  n_dyn_rows_ = 10 * nk;
  path_rows_.clear();
  if (thrust0_free_) {  // node 0's thrust is a variable: its ring and tilt rows too
    path_rows_.push_back({RowKind::kThrustLow, 0});
    path_rows_.push_back({RowKind::kThrustUp, 0});
    if (tilt) path_rows_.push_back({RowKind::kTilt, 0});
  }
  for (int k = 1; k < nodes; ++k) {
    path_rows_.push_back({RowKind::kThrustLow, k});
    path_rows_.push_back({RowKind::kThrustUp, k});
    if (tilt) path_rows_.push_back({RowKind::kTilt, k});
    if (glide && !(k == nodes - 1 && drop_final_glide_)) path_rows_.push_back({RowKind::kGlide, k});
    if (p.enable_max_speed) path_rows_.push_back({RowKind::kSpeed, k});
    if (p.enable_thrust_rate) path_rows_.push_back({RowKind::kRate, k - 1});
  }
  m_ = n_dyn_rows_ + static_cast<int>(path_rows_.size());

  sig_ = NlpSignature{nodes, kind,
                      static_cast<std::uint32_t>((glide ? 1u : 0u) | (tilt ? 2u : 0u) |
                                                 (p.enable_max_speed ? 4u : 0u) |
                                                 (p.enable_thrust_rate ? 8u : 0u) | (beta_ != 0.0 ? 16u : 0u) |
                                                 (drop_final_glide_ ? 32u : 0u) | (soft_glide_ ? 64u : 0u) |
                                                 (thrust0_free_ ? 128u : 0u)),
                      n_, m_};

  // Physical scales (a unit of each scaled variable is a typical magnitude of that quantity).
  const double g0 = std::max(p.gravity_I_mps2.norm(), 1e-3);
  const double Lr = std::max({(p.rf_I_m - p.r0_I_m).norm(), 10.0 * p.r_tol_m, 1.0});
  const double Vr = std::max({p.enable_max_speed ? p.v_max_mps : 0.0, p.v0_I_mps.norm(), p.vf_I_mps.norm(),
                             std::sqrt(g0 * Lr), 1e-3});
  const double Mf = std::max(p.mass_kg - p.mass_dry_kg, 0.01 * p.mass_kg);
  const double F = p.thrust_max_N;
  const double tf_ref = std::max(p.tf_min_s, std::min(p.tf_max_s, 2.0 * Lr / Vr + 5.0));
  const double Ur = p.enable_thrust_rate ? p.thrust_rate_max_Nps : F / tf_ref;
  const double Tf_scale = p.tf_max_s;

  x_l_.assign(static_cast<std::size_t>(n_), -kInf);
  x_u_.assign(static_cast<std::size_t>(n_), kInf);
  x_scale_.assign(static_cast<std::size_t>(n_), 1.0);
  auto set = [&](int i, double lo, double hi, double scale) {
    x_l_[static_cast<std::size_t>(i)] = lo;
    x_u_[static_cast<std::size_t>(i)] = hi;
    x_scale_[static_cast<std::size_t>(i)] = 1.0 / scale;
  };
  for (int k = 0; k < nodes; ++k) {
    for (int j = 0; j < 3; ++j) {
      set(R(k, j), -kInf, kInf, Lr);
      set(V(k, j), -kInf, kInf, Vr);
      set(T(k, j), -F, F, F);
    }
    set(Mass(k), p.mass_dry_kg, p.mass_kg, Mf);
    set(Eta(k), 0.0, p.enable_max_speed ? kInf : 0.0, Vr);
    set(Sigma(k), 0.0, soft_glide_ && k > 0 ? kInf : 0.0, Lr * Lr);
    if (tilt) x_l_[static_cast<std::size_t>(T(k, 0))] = 0.0;
    if (p.enable_glide_slope) x_l_[static_cast<std::size_t>(R(k, 0))] = p.glide_apex_I_m[0];
  }
  // Initial state: fixed (Ipopt removes fixed variables).
  for (int j = 0; j < 3; ++j) {
    set(R(0, j), p.r0_I_m[j], p.r0_I_m[j], Lr);
    set(V(0, j), p.v0_I_mps[j], p.v0_I_mps[j], Vr);
    if (!thrust0_free_) set(T(0, j), p.thrust0_I_N[j], p.thrust0_I_N[j], F);
  }
  set(Mass(0), p.mass_kg, p.mass_kg, Mf);
  set(Eta(0), 0.0, 0.0, Vr);
  // Final conditions (eq. 20-22) as per-axis boxes; min-error frees the horizontal position (eq. 32).
  const int kf = nodes - 1;
  for (int j = 0; j < 3; ++j) {
    if (j == 0 || !min_err) {
      const std::size_t i = static_cast<std::size_t>(R(kf, j));
      x_l_[i] = std::max(x_l_[i], p.rf_I_m[j] - p.r_tol_m);
      x_u_[i] = p.rf_I_m[j] + p.r_tol_m;
    }
    set(V(kf, j), p.vf_I_mps[j] - p.v_tol_mps, p.vf_I_mps[j] + p.v_tol_mps, Vr);
  }
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < 3; ++j) {
      const double ub = p.enable_thrust_rate ? p.thrust_rate_max_Nps : kInf;
      set(U(k, j), -ub, ub, Ur);
    }
  }
  set(Tf(), p.tf_min_s, p.tf_max_s, Tf_scale);

  g_l_.assign(static_cast<std::size_t>(m_), 0.0);
  g_u_.assign(static_cast<std::size_t>(m_), 0.0);
  g_scale_.assign(static_cast<std::size_t>(m_), 1.0);
  for (int k = 0; k < nk; ++k) {
    const std::size_t row = 10 * static_cast<std::size_t>(k);  // the 10 dynamics rows of stage k
    for (std::size_t j = 0; j < 3; ++j) {
      g_scale_[row + j] = 1.0 / Lr;
      g_scale_[row + 3 + j] = 1.0 / Vr;
      g_scale_[row + 7 + j] = 1.0 / F;
    }
    g_scale_[row + 6] = 1.0 / Mf;
  }
  for (std::size_t r = 0; r < path_rows_.size(); ++r) {
    const std::size_t row = static_cast<std::size_t>(n_dyn_rows_) + r;
    switch (path_rows_[r].kind) {
      case RowKind::kThrustLow:
        g_l_[row] = 0.0, g_u_[row] = kInf, g_scale_[row] = 1.0 / (F * F);
        break;
      case RowKind::kThrustUp:
        g_l_[row] = -kInf, g_u_[row] = 0.0, g_scale_[row] = 1.0 / (F * F);
        break;
      case RowKind::kTilt:
        g_l_[row] = 0.0, g_u_[row] = kInf, g_scale_[row] = 1.0 / (F * F);
        break;
      case RowKind::kGlide:
        g_l_[row] = 0.0, g_u_[row] = kInf, g_scale_[row] = 1.0 / (Lr * Lr);
        break;
      case RowKind::kSpeed:
        g_l_[row] = -kInf, g_u_[row] = 0.0, g_scale_[row] = 1.0 / (Vr * Vr);
        break;
      case RowKind::kRate:
        g_l_[row] = -kInf, g_u_[row] = 0.0, g_scale_[row] = 1.0 / (Ur * Ur);
        break;
    }
  }

  // Cost weights and objective scaling: eq. 19 is scaled so that one unit is the fuel available.
  const double fuel_scale = p.alpha_s_per_m / Mf;
  if (min_err) {
    err_weight_ = 1.0 / (Lr * Lr);
    fuel_weight_ = min_error_fuel_weight * fuel_scale;
    obj_scaling_ = 1.0;
  } else {
    err_weight_ = 0.0;
    fuel_weight_ = 1.0;
    obj_scaling_ = fuel_scale;
  }
  // Exact L1 penalty of the soft cone: a slack of Lr^2 at one node costs 10 x the fuel available, far
  // above the cone's multipliers on feasible plans (so the plan is the hard one whenever that exists).
  glide_weight_ = soft_glide_ ? 10.0 / (fuel_scale * Lr * Lr) : 0.0;

  // Derivative structure from one walk at a representative point (values are irrelevant). It depends
  // on the signature only (every emission is unconditional but for flags in it): reused while equal.
  if (structure_valid_ && structure_sig_ == sig_) return;
  structure_sig_ = sig_;
  structure_valid_ = true;
  std::vector<double> xr(static_cast<std::size_t>(n_));
  for (int i = 0; i < n_; ++i) {
    const std::size_t s = static_cast<std::size_t>(i);
    xr[s] = std::clamp(0.5 / x_scale_[s], x_l_[s], x_u_[s]);
  }
  for (int k = 0; k < nodes; ++k) xr[static_cast<std::size_t>(Mass(k))] = p.mass_kg;
  std::vector<double> lam(static_cast<std::size_t>(m_), 1.0);
  StructureBuilder jb(false);
  WalkJacobian(xr.data(), jb);
  jb.Move(jac_slot_, jac_row_, jac_col_);
  StructureBuilder hb(true);
  WalkHessian(xr.data(), 1.0, lam.data(), hb);
  hb.Move(hess_slot_, hess_row_, hess_col_);
}

std::vector<KktLayout> GuidanceNlp::KktLayouts() const {
  using Kind = KktLayout::Kind;
  std::vector<int> var_stage(static_cast<std::size_t>(n_), KktLayout::kArrow);
  for (int k = 0; k < nodes_; ++k) {
    for (int j = 0; j < kNodeVars; ++j) {
      var_stage[static_cast<std::size_t>(kNodeVars) * static_cast<std::size_t>(k) + static_cast<std::size_t>(j)] = k;
    }
  }
  for (int k = 0; k + 1 < nodes_; ++k) {
    for (int j = 0; j < 3; ++j) var_stage[static_cast<std::size_t>(U(k, j))] = k;
  }
  std::vector<int> eq_stage, pair_stage;
  for (int i = 0; i < n_dyn_rows_; ++i) eq_stage.push_back(i / 10 + 1);
  for (const PathRow& r : path_rows_) pair_stage.push_back(r.k);  // a rate row's k is its interval: U(k) lives in stage k
  const int n_pairs = static_cast<int>(pair_stage.size());

  auto build = [&](bool resto) {
    KktLayout l;
    l.num_stages = nodes_;
    l.num_pairs = n_pairs;
    auto add = [&l](Kind kind, int stage) {
      l.kind.push_back(kind);
      l.stage.push_back(stage);
    };
    for (int i = 0; i < n_; ++i) {
      const std::size_t s = static_cast<std::size_t>(i);
      if (x_l_[s] != x_u_[s]) add(Kind::kPrimal, var_stage[s]);
    }
    if (resto) {
      for (int twice = 0; twice < 2; ++twice) {
        for (int st : eq_stage) add(Kind::kPrimal, st);
      }
      for (int twice = 0; twice < 2; ++twice) {
        for (int st : pair_stage) add(Kind::kPrimal, st);
      }
    }
    for (int p = 0; p < n_pairs; ++p) add(Kind::kSlack, p);
    for (int st : eq_stage) add(Kind::kEqDual, st);
    for (int p = 0; p < n_pairs; ++p) add(Kind::kIneqDual, p);
    return l;
  };
  return {build(false), build(true)};
}

template <class Emit>
void GuidanceNlp::WalkJacobian(const double* x, Emit&& emit) const {
  const IntervalData d{inv_intervals_, p_.alpha_s_per_m, eps2_, p_.gravity_I_mps2};
  const int nk = nodes_ - 1;
  const double tf = x[Tf()];
  const double h = inv_intervals_ * tf;
  for (int k = 0; k < nk; ++k) {
    ad::Jet1<kZ> Q[10];
    IntervalJets(x, *this, k, d, Q);
    const int zi[kZ] = {Mass(k), T(k, 0), T(k, 1), T(k, 2), U(k, 0), U(k, 1), U(k, 2), Tf()};
    const int row0 = 10 * k;
    for (int j = 0; j < 3; ++j) {
      const int row = row0 + j;  // D_r = r+ - r - h v - Q_r
      emit(row, R(k + 1, j), 1.0);
      emit(row, R(k, j), -1.0);
      emit(row, V(k, j), -h);
      for (std::size_t i = 0; i < kZ; ++i) {
        emit(row, zi[i], -Q[j].g[i] - (i == 7 ? inv_intervals_ * x[V(k, j)] : 0.0));
      }
    }
    for (int j = 0; j < 3; ++j) {
      const int row = row0 + 3 + j;  // D_v = v+ - v - Q_v
      emit(row, V(k + 1, j), 1.0);
      emit(row, V(k, j), -1.0);
      for (std::size_t i = 0; i < kZ; ++i) emit(row, zi[i], -Q[3 + j].g[i]);
    }
    {
      const int row = row0 + 6;  // D_m = m+ - m - Q_m
      emit(row, Mass(k + 1), 1.0);
      for (std::size_t i = 0; i < kZ; ++i) emit(row, zi[i], -Q[6].g[i] - (i == 0 ? 1.0 : 0.0));
    }
    for (int j = 0; j < 3; ++j) {
      const int row = row0 + 7 + j;  // D_T = T+ - T - h u
      const std::size_t ju = static_cast<std::size_t>(j);
      emit(row, T(k + 1, j), 1.0);
      emit(row, zi[1 + ju], -1.0);
      emit(row, zi[4 + ju], -Q[7 + ju].g[4 + ju]);
      emit(row, zi[7], -Q[7 + ju].g[7]);
    }
  }
  for (std::size_t r = 0; r < path_rows_.size(); ++r) {
    const int row = n_dyn_rows_ + static_cast<int>(r);
    const int k = path_rows_[r].k;
    switch (path_rows_[r].kind) {
      case RowKind::kThrustLow:
        for (int j = 0; j < 3; ++j) emit(row, T(k, j), 2.0 * x[T(k, j)]);
        break;
      case RowKind::kThrustUp:
        for (int j = 0; j < 3; ++j) emit(row, T(k, j), 2.0 * x[T(k, j)]);
        if (beta_ != 0.0) {
          emit(row, R(k, 0),
               2.0 * thrust_up_c0_ * thrust_up_c0_ * beta_ * (1.0 - beta_ * x[R(k, 0)]));
        }
        break;
      case RowKind::kTilt:
        emit(row, T(k, 0), 2.0 * tan2_tilt_ * x[T(k, 0)]);
        emit(row, T(k, 1), -2.0 * x[T(k, 1)]);
        emit(row, T(k, 2), -2.0 * x[T(k, 2)]);
        break;
      case RowKind::kGlide:
        emit(row, R(k, 0), 2.0 * (x[R(k, 0)] - p_.glide_apex_I_m[0]));
        emit(row, R(k, 1), -2.0 * tan2_glide_ * (x[R(k, 1)] - p_.glide_apex_I_m[1]));
        emit(row, R(k, 2), -2.0 * tan2_glide_ * (x[R(k, 2)] - p_.glide_apex_I_m[2]));
        if (soft_glide_) emit(row, Sigma(k), 1.0);
        break;
      case RowKind::kSpeed:
        for (int j = 0; j < 3; ++j) emit(row, V(k, j), 2.0 * x[V(k, j)]);
        emit(row, Eta(k), -2.0 * (p_.v_max_mps + x[Eta(k)]));
        break;
      case RowKind::kRate:
        for (int j = 0; j < 3; ++j) emit(row, U(k, j), 2.0 * x[U(k, j)]);
        break;
    }
  }
}

template <class Emit>
void GuidanceNlp::WalkHessian(const double* x, double sigma, const double* lambda, Emit&& emit) const {
  const IntervalData d{inv_intervals_, p_.alpha_s_per_m, eps2_, p_.gravity_I_mps2};
  const int nk = nodes_ - 1;
  const double tf = x[Tf()];
  const double c = inv_intervals_;
  // Objective.
  const double wf = sigma * fuel_weight_;
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < 3; ++j) {
      emit(U(k, j), U(k, j), wf * 2.0 * p_.lambda1 * c * tf);
      emit(Tf(), U(k, j), wf * 2.0 * p_.lambda1 * c * x[U(k, j)]);
    }
  }
  for (int k = 1; k < nodes_; ++k) {
    const double w = (k == nodes_ - 1) ? 0.5 : 1.0;
    emit(Eta(k), Eta(k), wf * 2.0 * p_.lambda2 * c * tf * w);
    emit(Tf(), Eta(k), wf * 2.0 * p_.lambda2 * c * w * x[Eta(k)]);
  }
  if (err_weight_ != 0.0) {
    for (int j = 1; j < 3; ++j) emit(R(nodes_ - 1, j), R(nodes_ - 1, j), sigma * 2.0 * err_weight_);
  }
  // Dynamics: L += sum lambda_i D_i, D = linear - Q.
  for (int k = 0; k < nk; ++k) {
    ad::Jet2<kZ> Q[10];
    IntervalJets(x, *this, k, d, Q);
    const int zi[kZ] = {Mass(k), T(k, 0), T(k, 1), T(k, 2), U(k, 0), U(k, 1), U(k, 2), Tf()};
    const double* lk = lambda + static_cast<std::ptrdiff_t>(10) * k;
    std::size_t t = 0;
    for (std::size_t a = 0; a < kZ; ++a) {
      for (std::size_t b = 0; b <= a; ++b, ++t) {
        double s = 0.0;
        for (std::size_t i = 0; i < 10; ++i) s -= lk[i] * Q[i].h[t];
        emit(zi[a], zi[b], s);
      }
    }
    for (int j = 0; j < 3; ++j) emit(Tf(), V(k, j), -c * lk[j]);
  }
  for (std::size_t r = 0; r < path_rows_.size(); ++r) {
    const double l = lambda[n_dyn_rows_ + static_cast<int>(r)];
    const int k = path_rows_[r].k;
    switch (path_rows_[r].kind) {
      case RowKind::kThrustLow:
        for (int j = 0; j < 3; ++j) emit(T(k, j), T(k, j), 2.0 * l);
        break;
      case RowKind::kThrustUp:
        for (int j = 0; j < 3; ++j) emit(T(k, j), T(k, j), 2.0 * l);
        if (beta_ != 0.0) emit(R(k, 0), R(k, 0), -2.0 * l * std::pow(thrust_up_c0_ * beta_, 2));
        break;
      case RowKind::kTilt:
        emit(T(k, 0), T(k, 0), 2.0 * l * tan2_tilt_);
        emit(T(k, 1), T(k, 1), -2.0 * l);
        emit(T(k, 2), T(k, 2), -2.0 * l);
        break;
      case RowKind::kGlide:
        emit(R(k, 0), R(k, 0), 2.0 * l);
        emit(R(k, 1), R(k, 1), -2.0 * l * tan2_glide_);
        emit(R(k, 2), R(k, 2), -2.0 * l * tan2_glide_);
        break;
      case RowKind::kSpeed:
        for (int j = 0; j < 3; ++j) emit(V(k, j), V(k, j), 2.0 * l);
        emit(Eta(k), Eta(k), -2.0 * l);
        break;
      case RowKind::kRate:
        for (int j = 0; j < 3; ++j) emit(U(k, j), U(k, j), 2.0 * l);
        break;
    }
  }
}

double GuidanceNlp::Objective(const double* x) const {
  const int nk = nodes_ - 1;
  const double c = inv_intervals_;
  const double tf = x[Tf()];
  double su = 0.0, se = 0.0;
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < 3; ++j) su += x[U(k, j)] * x[U(k, j)];
  }
  for (int k = 1; k < nodes_; ++k) {
    const double w = (k == nodes_ - 1) ? 0.5 : 1.0;
    se += w * x[Eta(k)] * x[Eta(k)];
  }
  // integral |T| dt = fuel / alpha exactly under the RK4 mass update (the cost and the mass agree).
  const double fuel_cost = (x[Mass(0)] - x[Mass(nk)]) / p_.alpha_s_per_m + c * tf * (p_.lambda1 * su + p_.lambda2 * se);
  double f = fuel_weight_ * fuel_cost;
  if (soft_glide_) {
    for (int k = 1; k < nodes_; ++k) f += glide_weight_ * x[Sigma(k)];
  }
  if (err_weight_ != 0.0) {
    for (int j = 1; j < 3; ++j) f += err_weight_ * std::pow(x[R(nk, j)] - p_.rf_I_m[j], 2);
  }
  return f;
}

void GuidanceNlp::EvalConstraints(const double* x, double* g) const {
  const IntervalData d{inv_intervals_, p_.alpha_s_per_m, eps2_, p_.gravity_I_mps2};
  const int nk = nodes_ - 1;
  const double h = inv_intervals_ * x[Tf()];
  for (int k = 0; k < nk; ++k) {
    double T[3], u[3], Q[10];
    for (int j = 0; j < 3; ++j) {
      T[j] = x[this->T(k, j)];
      u[j] = x[U(k, j)];
    }
    IntervalQ(x[Mass(k)], T, u, x[Tf()], d, Q);
    double* gk = g + static_cast<std::ptrdiff_t>(10) * k;
    for (int j = 0; j < 3; ++j) {
      gk[j] = x[R(k + 1, j)] - x[R(k, j)] - h * x[V(k, j)] - Q[j];
      gk[3 + j] = x[V(k + 1, j)] - x[V(k, j)] - Q[3 + j];
      gk[7 + j] = x[this->T(k + 1, j)] - x[this->T(k, j)] - Q[7 + j];
    }
    gk[6] = x[Mass(k + 1)] - x[Mass(k)] - Q[6];
  }
  for (std::size_t r = 0; r < path_rows_.size(); ++r) {
    double& out = g[n_dyn_rows_ + static_cast<int>(r)];
    const int k = path_rows_[r].k;
    const double t0 = x[T(k, 0)], t1 = x[T(k, 1)], t2 = x[T(k, 2)];
    switch (path_rows_[r].kind) {
      case RowKind::kThrustLow:
        out = t0 * t0 + t1 * t1 + t2 * t2 - p_.thrust_min_N * p_.thrust_min_N;
        break;
      case RowKind::kThrustUp:
        out = t0 * t0 + t1 * t1 + t2 * t2 - std::pow(thrust_up_c0_ * (1.0 - beta_ * x[R(k, 0)]), 2);
        break;
      case RowKind::kTilt:
        out = tan2_tilt_ * t0 * t0 - t1 * t1 - t2 * t2;
        break;
      case RowKind::kGlide: {
        const double du = x[R(k, 0)] - p_.glide_apex_I_m[0];
        const double de = x[R(k, 1)] - p_.glide_apex_I_m[1];
        const double dn = x[R(k, 2)] - p_.glide_apex_I_m[2];
        out = du * du - tan2_glide_ * (de * de + dn * dn) + (soft_glide_ ? x[Sigma(k)] : 0.0);
        break;
      }
      case RowKind::kSpeed: {
        double vv = 0.0;
        for (int j = 0; j < 3; ++j) vv += x[V(k, j)] * x[V(k, j)];
        out = vv - std::pow(p_.v_max_mps + x[Eta(k)], 2);
        break;
      }
      case RowKind::kRate: {
        double uu = 0.0;
        for (int j = 0; j < 3; ++j) uu += x[U(k, j)] * x[U(k, j)];
        out = uu - p_.thrust_rate_max_Nps * p_.thrust_rate_max_Nps;
        break;
      }
    }
  }
}

double GuidanceNlp::MaxScaledViolation(const double* x, const double* g) const {
  double worst = 0.0;
  for (int i = 0; i < n_; ++i) {
    const std::size_t s = static_cast<std::size_t>(i);
    worst = std::max(worst, std::max(x_l_[s] - x[i], x[i] - x_u_[s]) * x_scale_[s]);
  }
  std::vector<double> own;
  if (g == nullptr) {
    own.resize(static_cast<std::size_t>(m_));
    EvalConstraints(x, own.data());
    g = own.data();
  }
  for (int i = 0; i < m_; ++i) {
    const std::size_t s = static_cast<std::size_t>(i);
    worst = std::max(worst, std::max(g_l_[s] - g[i], g[i] - g_u_[s]) * g_scale_[s]);
  }
  return worst;
}

bool GuidanceNlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                               Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) {
  n = n_;
  m = m_;
  nnz_jac_g = static_cast<Ipopt::Index>(jac_row_.size());
  nnz_h_lag = static_cast<Ipopt::Index>(hess_row_.size());
  index_style = C_STYLE;
  return true;
}

bool GuidanceNlp::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                                  Ipopt::Number* g_l, Ipopt::Number* g_u) {
  std::copy_n(x_l_.begin(), n, x_l);
  std::copy_n(x_u_.begin(), n, x_u);
  std::copy_n(g_l_.begin(), m, g_l);
  std::copy_n(g_u_.begin(), m, g_u);
  return true;
}

bool GuidanceNlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                                     Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                                     Ipopt::Number* lambda) {
  if (init_x) {
    if (static_cast<int>(x_start.size()) != n) return false;
    std::copy(x_start.begin(), x_start.end(), x);
  }
  if (init_z) {
    if (static_cast<int>(z_l_start.size()) != n || static_cast<int>(z_u_start.size()) != n) return false;
    std::copy(z_l_start.begin(), z_l_start.end(), z_L);
    std::copy(z_u_start.begin(), z_u_start.end(), z_U);
  }
  if (init_lambda) {
    if (static_cast<int>(lambda_start.size()) != m) return false;
    std::copy(lambda_start.begin(), lambda_start.end(), lambda);
  }
  return true;
}

bool GuidanceNlp::get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index n,
                                         Ipopt::Number* x_scaling, bool& use_g_scaling, Ipopt::Index m,
                                         Ipopt::Number* g_scaling) {
  obj_scaling = obj_scaling_;
  use_x_scaling = true;
  use_g_scaling = true;
  std::copy_n(x_scale_.begin(), n, x_scaling);
  std::copy_n(g_scale_.begin(), m, g_scaling);
  return true;
}

bool GuidanceNlp::eval_f(Ipopt::Index /*n*/, const Ipopt::Number* x, bool /*new_x*/, Ipopt::Number& obj_value) {
  obj_value = Objective(x);
  return std::isfinite(obj_value);
}

bool GuidanceNlp::eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool /*new_x*/, Ipopt::Number* grad_f) {
  std::fill_n(grad_f, n, 0.0);
  const int nk = nodes_ - 1;
  const double c = inv_intervals_;
  const double tf = x[Tf()];
  const double wf = fuel_weight_;
  grad_f[Mass(0)] = wf / p_.alpha_s_per_m;
  grad_f[Mass(nk)] = -wf / p_.alpha_s_per_m;
  double su = 0.0, se = 0.0;
  for (int k = 0; k < nk; ++k) {
    for (int j = 0; j < 3; ++j) {
      su += x[U(k, j)] * x[U(k, j)];
      grad_f[U(k, j)] = wf * 2.0 * p_.lambda1 * c * tf * x[U(k, j)];
    }
  }
  for (int k = 1; k < nodes_; ++k) {
    const double w = (k == nodes_ - 1) ? 0.5 : 1.0;
    se += w * x[Eta(k)] * x[Eta(k)];
    grad_f[Eta(k)] = wf * 2.0 * p_.lambda2 * c * tf * w * x[Eta(k)];
  }
  grad_f[Tf()] = wf * c * (p_.lambda1 * su + p_.lambda2 * se);
  if (soft_glide_) {
    for (int k = 1; k < nodes_; ++k) grad_f[Sigma(k)] = glide_weight_;
  }
  if (err_weight_ != 0.0) {
    for (int j = 1; j < 3; ++j) grad_f[R(nk, j)] = 2.0 * err_weight_ * (x[R(nk, j)] - p_.rf_I_m[j]);
  }
  return true;
}

bool GuidanceNlp::eval_g(Ipopt::Index /*n*/, const Ipopt::Number* x, bool /*new_x*/, Ipopt::Index m,
                         Ipopt::Number* g) {
  EvalConstraints(x, g);
  for (int i = 0; i < m; ++i) {
    if (!std::isfinite(g[i])) return false;
  }
  return true;
}

bool GuidanceNlp::eval_jac_g(Ipopt::Index /*n*/, const Ipopt::Number* x, bool /*new_x*/, Ipopt::Index /*m*/,
                             Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                             Ipopt::Number* values) {
  if (values == nullptr) {
    std::copy(jac_row_.begin(), jac_row_.end(), iRow);
    std::copy(jac_col_.begin(), jac_col_.end(), jCol);
    return true;
  }
  std::fill_n(values, nele_jac, 0.0);
  WalkJacobian(x, ValueSink(jac_slot_, values));
  return true;
}

bool GuidanceNlp::eval_h(Ipopt::Index /*n*/, const Ipopt::Number* x, bool /*new_x*/, Ipopt::Number obj_factor,
                         Ipopt::Index /*m*/, const Ipopt::Number* lambda, bool /*new_lambda*/,
                         Ipopt::Index nele_hess, Ipopt::Index* iRow, Ipopt::Index* jCol,
                         Ipopt::Number* values) {
  if (values == nullptr) {
    std::copy(hess_row_.begin(), hess_row_.end(), iRow);
    std::copy(hess_col_.begin(), hess_col_.end(), jCol);
    return true;
  }
  std::fill_n(values, nele_hess, 0.0);
  WalkHessian(x, obj_factor, lambda, ValueSink(hess_slot_, values));
  return true;
}

bool GuidanceNlp::intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number,
                                        Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                                        Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                                        const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  if (mode == Ipopt::RestorationPhaseMode) restoration = true;
  last_iter = iter;
  if (use_deadline && std::chrono::steady_clock::now() >= deadline) {
    deadline_hit = true;
    return false;
  }
  return true;
}

void GuidanceNlp::finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                                    const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                                    const Ipopt::Number* g, const Ipopt::Number* lambda,
                                    Ipopt::Number obj_value, const Ipopt::IpoptData*,
                                    Ipopt::IpoptCalculatedQuantities*) {
  solver_return = status;
  x_sol.assign(x, x + n);
  z_l_sol.assign(z_L, z_L + n);
  z_u_sol.assign(z_U, z_U + n);
  lambda_sol.assign(lambda, lambda + m);
  g_sol.assign(g, g + m);
  obj_sol = obj_value;
}

}  // namespace fsvf::guidance
