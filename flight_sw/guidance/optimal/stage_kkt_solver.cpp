#include "flight_sw/guidance/optimal/stage_kkt_solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

// LAPACK (Debian liblapack, gfortran ABI: one hidden length argument per CHARACTER argument).
extern "C" {
void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work,
             const int* lwork, int* info, std::size_t uplo_len);
void dsytrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t uplo_len);
}

namespace fsvf::guidance {
namespace {

using Kind = KktLayout::Kind;

bool IsStageRow(Kind k) { return k == Kind::kPrimal || k == Kind::kEqDual; }
std::size_t Z(int i) { return static_cast<std::size_t>(i); }

}  // namespace

StageKktSolver::Status StageKktSolver::Fail(std::string message) {
  error_ = std::move(message);
  factored_ = false;
  analysed_ = false;
  return Status::kUnsupported;
}

int StageKktSolver::MaxStageSize() const {
  int m = 0;
  for (const Stage& s : stages_) m = std::max(m, s.size);
  return m;
}

StageKktSolver::Status StageKktSolver::Analyse(const KktLayout& layout, int n, int nz, const int* irn,
                                               const int* jcn) {
  factored_ = false;
  analysed_ = false;
  error_.clear();
  if (n != layout.Dimension() || static_cast<int>(layout.stage.size()) != n) {
    return Fail("augmented system has " + std::to_string(n) + " rows, layout " +
                std::to_string(layout.Dimension()));
  }
  layout_ = layout;
  n_ = n;
  nz_ = nz;
  const int ns = layout.num_stages;
  stages_.assign(Z(ns), Stage{});
  arrow_rows_.clear();
  pairs_.assign(Z(layout.num_pairs), Pair{});
  local_.assign(Z(n), -1);
  for (int r = 0; r < n; ++r) {
    const Kind k = layout.kind[Z(r)];
    const int s = layout.stage[Z(r)];
    if (IsStageRow(k)) {
      if (s == KktLayout::kArrow) {
        local_[Z(r)] = static_cast<int>(arrow_rows_.size());
        arrow_rows_.push_back(r);
      } else if (s >= 0 && s < ns) {
        Stage& st = stages_[Z(s)];
        local_[Z(r)] = st.size++;
        st.rows.push_back(r);
      } else {
        return Fail("row " + std::to_string(r) + ": stage " + std::to_string(s) + " out of range");
      }
    } else {
      if (s < 0 || s >= layout.num_pairs) return Fail("row " + std::to_string(r) + ": bad pair index");
      int& slot = k == Kind::kSlack ? pairs_[Z(s)].s_row : pairs_[Z(s)].d_row;
      if (slot != -1) return Fail("pair " + std::to_string(s) + " has two rows of one kind");
      slot = r;
    }
  }
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    if (pairs_[p].s_row < 0 || pairs_[p].d_row < 0) return Fail("pair " + std::to_string(p) + " incomplete");
  }

  // Pass 1: couplings between consecutive stages and each pair's Jd pattern.
  std::vector<std::vector<int>> coupled(Z(ns));
  std::vector<std::vector<int>> jd(pairs_.size());
  for (int e = 0; e < nz; ++e) {
    int i = irn[e] - 1, j = jcn[e] - 1;
    if (i < 0 || j < 0 || i >= n || j >= n) return Fail("entry " + std::to_string(e) + " out of range");
    Kind ki = layout.kind[Z(i)], kj = layout.kind[Z(j)];
    if (IsStageRow(ki) && IsStageRow(kj)) {
      int si = layout.stage[Z(i)], sj = layout.stage[Z(j)];
      if (si == sj || si == KktLayout::kArrow || sj == KktLayout::kArrow) continue;
      if (si > sj) std::swap(i, j), std::swap(si, sj);
      if (sj != si + 1) {
        return Fail("rows " + std::to_string(i) + " and " + std::to_string(j) + " couple stages " +
                    std::to_string(si) + " and " + std::to_string(sj));
      }
      coupled[Z(si)].push_back(local_[Z(j)]);
      continue;
    }
    if (kj == Kind::kIneqDual && ki != Kind::kIneqDual) std::swap(i, j), std::swap(ki, kj);
    if (ki == Kind::kSlack || kj == Kind::kSlack) {
      const int p = layout.stage[Z(ki == Kind::kSlack ? i : j)];
      const int other = ki == Kind::kSlack ? j : i;
      if (other != pairs_[Z(p)].s_row && other != pairs_[Z(p)].d_row) {
        return Fail("slack row of pair " + std::to_string(p) + " couples to row " + std::to_string(other));
      }
      continue;
    }
    // ki is an inequality dual here.
    const int p = layout.stage[Z(i)];
    if (kj == Kind::kIneqDual) {
      if (i != j) return Fail("inequality duals " + std::to_string(i) + " and " + std::to_string(j) + " couple");
      continue;
    }
    if (kj != Kind::kPrimal || layout.stage[Z(j)] == KktLayout::kArrow) {
      return Fail("inequality row of pair " + std::to_string(p) + " couples to row " + std::to_string(j));
    }
    Pair& pr = pairs_[Z(p)];
    const int sj = layout.stage[Z(j)];
    if (pr.stage == -2) pr.stage = sj;
    if (pr.stage != sj) return Fail("inequality row of pair " + std::to_string(p) + " spans two stages");
    jd[Z(p)].push_back(local_[Z(j)]);
  }

  // Arena layout.
  int off = 0;
  int zoff = 0;
  const int na = static_cast<int>(arrow_rows_.size());
  for (int s = 0; s < ns; ++s) {
    Stage& st = stages_[Z(s)];
    std::vector<int>& c = coupled[Z(s)];
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    st.coupled = c;
    st.d_off = off;
    off += st.size * st.size;
    st.e_off = off;
    off += static_cast<int>(st.coupled.size()) * st.size;
    st.f_off = off;
    off += na * st.size;
    st.ipiv.assign(Z(st.size), 0);
    st.x.assign(Z(st.size) * (st.coupled.size() + Z(na)), 0.0);
    st.z_off = zoff;
    zoff += st.size;
  }
  dt_off_ = off;
  off += na * na;
  dt_ipiv_.assign(Z(na), 0);
  for (Pair& pr : pairs_) {
    pr.s_off = off++;
    pr.c_off = off++;
    pr.dd_off = off++;
  }
  jd_off_ = off;
  jd_loc_.clear();
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    std::vector<int>& v = jd[p];
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    pairs_[p].jd_begin = static_cast<int>(jd_loc_.size());
    jd_loc_.insert(jd_loc_.end(), v.begin(), v.end());
    pairs_[p].jd_end = static_cast<int>(jd_loc_.size());
  }
  off += static_cast<int>(jd_loc_.size());
  arena_.assign(Z(off), 0.0);
  z_.assign(Z(zoff + na), 0.0);
  work_.assign(Z(std::max(1, MaxStageSize() + na) * 64), 0.0);

  // Pass 2: destination of every triplet.
  dest_.assign(Z(nz), -1);
  auto coupled_index = [&](int s, int local_next) {
    const std::vector<int>& c = stages_[Z(s)].coupled;
    return static_cast<int>(std::lower_bound(c.begin(), c.end(), local_next) - c.begin());
  };
  for (int e = 0; e < nz; ++e) {
    int i = irn[e] - 1, j = jcn[e] - 1;
    Kind ki = layout.kind[Z(i)], kj = layout.kind[Z(j)];
    if (IsStageRow(ki) && IsStageRow(kj)) {
      int si = layout.stage[Z(i)], sj = layout.stage[Z(j)];
      int li = local_[Z(i)], lj = local_[Z(j)];
      if (si == sj) {
        if (li < lj) std::swap(li, lj);
        if (si == KktLayout::kArrow) {
          dest_[Z(e)] = dt_off_ + lj * na + li;
        } else {
          const Stage& st = stages_[Z(si)];
          dest_[Z(e)] = st.d_off + lj * st.size + li;
        }
      } else if (si == KktLayout::kArrow || sj == KktLayout::kArrow) {
        if (sj == KktLayout::kArrow) std::swap(si, sj), std::swap(li, lj);  // li: arrow
        const Stage& st = stages_[Z(sj)];
        dest_[Z(e)] = st.f_off + li * st.size + lj;
      } else {
        if (si > sj) std::swap(si, sj), std::swap(li, lj);  // si = sj - 1
        const Stage& st = stages_[Z(si)];
        dest_[Z(e)] = st.e_off + coupled_index(si, lj) * st.size + li;
      }
      continue;
    }
    if (kj == Kind::kIneqDual && ki != Kind::kIneqDual) std::swap(i, j), std::swap(ki, kj);
    if (ki == Kind::kSlack || kj == Kind::kSlack) {
      const Pair& pr = pairs_[Z(layout.stage[Z(ki == Kind::kSlack ? i : j)])];
      dest_[Z(e)] = (i == j) ? pr.s_off : pr.c_off;
      continue;
    }
    const Pair& pr = pairs_[Z(layout.stage[Z(i)])];
    if (kj == Kind::kIneqDual) {
      dest_[Z(e)] = pr.dd_off;
      continue;
    }
    const auto b = jd_loc_.begin() + pr.jd_begin, en = jd_loc_.begin() + pr.jd_end;
    dest_[Z(e)] = jd_off_ + static_cast<int>(std::lower_bound(b, en, local_[Z(j)]) - jd_loc_.begin());
  }
  analysed_ = true;
  return Status::kOk;
}

int StageKktSolver::CountNegative(const double* a, int n, const int* ipiv) {
  int neg = 0;
  for (int k = 0; k < n; ++k) {
    const double d = a[k * n + k];
    if (ipiv[k] > 0) {
      neg += d < 0.0 ? 1 : 0;
    } else {  // 2x2 block (k, k + 1), lower triangle
      const double b = a[k * n + k + 1], c = a[(k + 1) * n + k + 1];
      const double det = d * c - b * b;
      neg += det < 0.0 ? 1 : (d + c < 0.0 ? 2 : 0);
      ++k;
    }
  }
  return neg;
}

StageKktSolver::Status StageKktSolver::Factor(const double* a, int& neg_eigenvalues) {
  factored_ = false;
  neg_eigenvalues = 0;
  if (!analysed_) return Fail("Factor without a successful Analyse");
  std::fill(arena_.begin(), arena_.end(), 0.0);
  for (int e = 0; e < nz_; ++e) arena_[Z(dest_[Z(e)])] += a[e];
  double* ar = arena_.data();
  const int na = static_cast<int>(arrow_rows_.size());
  int neg = 0;

  // Inequality pairs: slack pivot Ss > 0, then the dual's pivot -q < 0; Jd^T Jd / q joins the stage.
  for (Pair& pr : pairs_) {
    const double s = ar[pr.s_off];
    pr.c = ar[pr.c_off];
    const double q = pr.c * pr.c / s - ar[pr.dd_off];
    if (!(s > 0.0) || !(q > 0.0) || !std::isfinite(q)) return Status::kSingular;
    pr.inv_s = 1.0 / s;
    pr.inv_q = 1.0 / q;
    neg += 1;
    if (pr.stage < 0) continue;
    Stage& st = stages_[Z(pr.stage)];
    for (int u = pr.jd_begin; u < pr.jd_end; ++u) {
      const double vu = ar[jd_off_ + u] * pr.inv_q;
      const int lu = jd_loc_[Z(u)];
      for (int w = pr.jd_begin; w < pr.jd_end; ++w) {
        const int lw = jd_loc_[Z(w)];
        if (lw <= lu) ar[st.d_off + lw * st.size + lu] += vu * ar[jd_off_ + w];
      }
    }
  }

  const char lower = 'L';
  const int lwork = static_cast<int>(work_.size());
  double* dt = ar + dt_off_;
  for (std::size_t s = 0; s < stages_.size(); ++s) {
    Stage& st = stages_[s];
    const int nb = st.size;
    if (nb == 0) continue;
    double* m = ar + st.d_off;
    int info = 0;
    dsytrf_(&lower, &nb, m, &nb, st.ipiv.data(), work_.data(), &lwork, &info, 1);
    if (info != 0) return Status::kSingular;
    neg += CountNegative(m, nb, st.ipiv.data());
    const int nc = static_cast<int>(st.coupled.size());
    const int nrhs = nc + na;
    if (nrhs == 0) continue;
    const double* e = ar + st.e_off;
    const double* f = ar + st.f_off;
    double* x = st.x.data();
    for (int r = 0; r < nc; ++r) {
      for (int k = 0; k < nb; ++k) x[r * nb + k] = e[r * nb + k];
    }
    for (int q = 0; q < na; ++q) {
      for (int k = 0; k < nb; ++k) x[(nc + q) * nb + k] = f[q * nb + k];
    }
    dsytrs_(&lower, &nb, &nrhs, m, &nb, st.ipiv.data(), x, &nb, &info, 1);
    if (info != 0) return Status::kSingular;
    if (s + 1 < stages_.size()) {
      Stage& nx = stages_[s + 1];
      double* dn = ar + nx.d_off;
      double* fn = ar + nx.f_off;
      for (int cj = 0; cj < nc; ++cj) {
        const double* xc = x + cj * nb;
        const int lj = st.coupled[Z(cj)];
        for (int ci = cj; ci < nc; ++ci) {  // coupled is sorted: li >= lj
          const double* er = e + ci * nb;
          double sum = 0.0;
          for (int k = 0; k < nb; ++k) sum += er[k] * xc[k];
          dn[lj * nx.size + st.coupled[Z(ci)]] -= sum;
        }
        for (int q = 0; q < na; ++q) {
          const double* fr = f + q * nb;
          double sum = 0.0;
          for (int k = 0; k < nb; ++k) sum += fr[k] * xc[k];
          fn[q * nx.size + lj] -= sum;
        }
      }
    }
    for (int q2 = 0; q2 < na; ++q2) {
      const double* xc = x + (nc + q2) * nb;
      for (int q1 = q2; q1 < na; ++q1) {
        const double* fr = f + q1 * nb;
        double sum = 0.0;
        for (int k = 0; k < nb; ++k) sum += fr[k] * xc[k];
        dt[q2 * na + q1] -= sum;
      }
    }
  }
  if (na > 0) {
    int info = 0;
    dsytrf_(&lower, &na, dt, &na, dt_ipiv_.data(), work_.data(), &lwork, &info, 1);
    if (info != 0) return Status::kSingular;
    neg += CountNegative(dt, na, dt_ipiv_.data());
  }
  neg_eigenvalues = neg;
  factored_ = true;
  return Status::kOk;
}

void StageKktSolver::Solve(double* rhs) {
  if (!factored_) return;
  const double* ar = arena_.data();
  const int na = static_cast<int>(arrow_rows_.size());
  double* za = z_.data() + (z_.size() - Z(na));
  for (const Stage& st : stages_) {
    for (int l = 0; l < st.size; ++l) z_[Z(st.z_off + l)] = rhs[st.rows[Z(l)]];
  }
  for (int q = 0; q < na; ++q) za[q] = rhs[arrow_rows_[Z(q)]];
  // Condense the inequality pairs: rx += Jd^T (rd - c rs / Ss) / q.
  for (const Pair& pr : pairs_) {
    if (pr.stage < 0) continue;
    const double t = (rhs[pr.d_row] - pr.c * rhs[pr.s_row] * pr.inv_s) * pr.inv_q;
    double* zs = z_.data() + stages_[Z(pr.stage)].z_off;
    for (int u = pr.jd_begin; u < pr.jd_end; ++u) zs[jd_loc_[Z(u)]] += ar[jd_off_ + u] * t;
  }
  const char lower = 'L';
  const int one = 1;
  int info = 0;
  // Forward: w_k = M_k^-1 z_k; z_k+1 -= E_k w_k; z_arrow -= F_k w_k.
  for (std::size_t s = 0; s < stages_.size(); ++s) {
    const Stage& st = stages_[s];
    const int nb = st.size;
    if (nb == 0) continue;
    double* w = z_.data() + st.z_off;
    dsytrs_(&lower, &nb, &one, ar + st.d_off, &nb, st.ipiv.data(), w, &nb, &info, 1);
    const double* e = ar + st.e_off;
    const double* f = ar + st.f_off;
    if (s + 1 < stages_.size()) {
      double* zn = z_.data() + stages_[s + 1].z_off;
      for (std::size_t c = 0; c < st.coupled.size(); ++c) {
        double sum = 0.0;
        for (int k = 0; k < nb; ++k) sum += e[c * Z(nb) + Z(k)] * w[k];
        zn[st.coupled[c]] -= sum;
      }
    }
    for (int q = 0; q < na; ++q) {
      double sum = 0.0;
      for (int k = 0; k < nb; ++k) sum += f[q * nb + k] * w[k];
      za[q] -= sum;
    }
  }
  if (na > 0) dsytrs_(&lower, &na, &one, ar + dt_off_, &na, dt_ipiv_.data(), za, &na, &info, 1);
  // Backward: x_k = w_k - M_k^-1 (E_k^T x_k+1 + F_k^T x_arrow).
  for (std::size_t s = stages_.size(); s-- > 0;) {
    const Stage& st = stages_[s];
    const int nb = st.size;
    if (nb == 0) continue;
    double* w = z_.data() + st.z_off;
    const int nc = static_cast<int>(st.coupled.size());
    const double* x = st.x.data();
    if (s + 1 < stages_.size()) {
      const double* xn = z_.data() + stages_[s + 1].z_off;
      for (int c = 0; c < nc; ++c) {
        const double v = xn[st.coupled[Z(c)]];
        if (v == 0.0) continue;
        for (int k = 0; k < nb; ++k) w[k] -= x[c * nb + k] * v;
      }
    }
    for (int q = 0; q < na; ++q) {
      const double v = za[q];
      for (int k = 0; k < nb; ++k) w[k] -= x[(nc + q) * nb + k] * v;
    }
  }
  for (const Stage& st : stages_) {
    for (int l = 0; l < st.size; ++l) rhs[st.rows[Z(l)]] = z_[Z(st.z_off + l)];
  }
  for (int q = 0; q < na; ++q) rhs[arrow_rows_[Z(q)]] = za[q];
  // Expand the pairs: y = (Jd x - rd + c rs / Ss) / q; s = (rs - c y) / Ss.
  for (const Pair& pr : pairs_) {
    double jx = 0.0;
    if (pr.stage >= 0) {
      const double* xs = z_.data() + stages_[Z(pr.stage)].z_off;
      for (int u = pr.jd_begin; u < pr.jd_end; ++u) jx += ar[jd_off_ + u] * xs[jd_loc_[Z(u)]];
    }
    const double rs = rhs[pr.s_row], rd = rhs[pr.d_row];
    const double y = (jx - rd + pr.c * rs * pr.inv_s) * pr.inv_q;
    rhs[pr.d_row] = y;
    rhs[pr.s_row] = (rs - pr.c * y) * pr.inv_s;
  }
}

}  // namespace fsvf::guidance
