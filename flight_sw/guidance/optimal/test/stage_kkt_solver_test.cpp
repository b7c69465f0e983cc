// StageKktSolver against a dense reference (Eigen LU for the solution, a symmetric eigensolver for the
// inertia) on random systems with Ipopt's augmented structure: stages, an arrow row, slack pairs.
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "flight_sw/guidance/optimal/stage_kkt_solver.hpp"

namespace {

using fsvf::guidance::KktLayout;
using fsvf::guidance::StageKktSolver;
using Kind = KktLayout::Kind;

struct System {
  KktLayout layout;
  std::vector<int> irn, jcn;  // 1-based, as MA27 gets them
  std::vector<double> a;
  Eigen::MatrixXd dense;
};

// Rows [x | s | c | d] like Ipopt's: x and c rows spread over `stages` stages plus one arrow x row.
// Couplings only within a stage, between consecutive stages and to the arrow. W may be indefinite.
// zero_diag: some primal rows get no diagonal (they need the equality dual next to them: 2x2 pivots).
System MakeSystem(std::uint32_t seed, int stages, bool indefinite, bool zero_diag) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  System sys;
  KktLayout& l = sys.layout;
  const int nx_per = 5, nc_per = 3, nd_per = 2;
  std::vector<int> x_stage, c_stage, d_stage;
  for (int s = 0; s < stages; ++s) {
    for (int i = 0; i < nx_per; ++i) x_stage.push_back(s);
  }
  x_stage.push_back(KktLayout::kArrow);
  for (int s = 1; s < stages; ++s) {
    for (int i = 0; i < nc_per; ++i) c_stage.push_back(s);
  }
  for (int s = 0; s < stages; ++s) {
    for (int i = 0; i < nd_per; ++i) d_stage.push_back(s);
  }
  const int nx = static_cast<int>(x_stage.size()), nc = static_cast<int>(c_stage.size());
  const int nd = static_cast<int>(d_stage.size());
  for (int s : x_stage) l.kind.push_back(Kind::kPrimal), l.stage.push_back(s);
  for (int p = 0; p < nd; ++p) l.kind.push_back(Kind::kSlack), l.stage.push_back(p);
  for (int s : c_stage) l.kind.push_back(Kind::kEqDual), l.stage.push_back(s);
  for (int p = 0; p < nd; ++p) l.kind.push_back(Kind::kIneqDual), l.stage.push_back(p);
  l.num_stages = stages;
  l.num_pairs = nd;
  const int n = l.Dimension();
  sys.dense = Eigen::MatrixXd::Zero(n, n);
  auto put = [&](int i, int j, double v) {  // random triangle, sometimes split into two duplicates
    const bool lower = (rng() & 1u) != 0u;
    const int r = lower ? std::max(i, j) : std::min(i, j), c = lower ? std::min(i, j) : std::max(i, j);
    if ((rng() % 4u) == 0u) {
      sys.irn.push_back(r + 1), sys.jcn.push_back(c + 1), sys.a.push_back(0.25 * v);
      sys.irn.push_back(c + 1), sys.jcn.push_back(r + 1), sys.a.push_back(0.75 * v);
    } else {
      sys.irn.push_back(r + 1), sys.jcn.push_back(c + 1), sys.a.push_back(v);
    }
    sys.dense(i, j) += v;
    if (i != j) sys.dense(j, i) += v;
  };
  auto adjacent = [](int a, int b) {
    return a == b || a == KktLayout::kArrow || b == KktLayout::kArrow || a == b + 1 || b == a + 1;
  };
  // W + Sigma_x (+ delta_x).
  for (int i = 0; i < nx; ++i) {
    const bool no_diag = zero_diag && (i % nx_per == 1 || i % nx_per == 3) && x_stage[i] >= 1;
    if (!no_diag) put(i, i, indefinite && i % 7 == 2 ? -2.0 - u(rng) : 2.0 + u(rng));
    for (int j = 0; j < i; ++j) {
      if (adjacent(x_stage[i], x_stage[j]) && (rng() % 3u) == 0u) put(i, j, 0.3 * u(rng));
    }
  }
  // Slack pairs: Sigma_s on s, -1 between s and d, -delta_d on d, Jd within the pair's stage.
  const int s0 = nx, c0 = nx + nd, d0 = nx + nd + nc;
  for (int p = 0; p < nd; ++p) {
    put(s0 + p, s0 + p, 0.5 + 0.5 * (u(rng) + 1.0));
    put(d0 + p, s0 + p, -1.0);
    if (p % 2 == 0) put(d0 + p, d0 + p, -1e-8);
    for (int j = 0; j < nx; ++j) {
      if (x_stage[j] == d_stage[p] && (rng() % 2u) == 0u) put(d0 + p, j, u(rng));
    }
  }
  // Equality duals of stage s: defects from stage s - 1 to s (identity on stage s's first rows).
  for (int i = 0; i < nc; ++i) {
    const int s = c_stage[i];
    const int k = i % nc_per;
    constexpr int kTarget[3] = {1, 3, 0};  // rows 1 and 3 of the stage may lack a diagonal
    put(c0 + i, s * nx_per + kTarget[k], 1.0);
    for (int j = 0; j < nx; ++j) {
      if ((x_stage[j] == s - 1 || x_stage[j] == KktLayout::kArrow) && (rng() % 2u) == 0u) put(c0 + i, j, u(rng));
    }
  }
  return sys;
}

int DenseNegativeEigenvalues(const Eigen::MatrixXd& m) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m);
  int neg = 0;
  for (int i = 0; i < m.rows(); ++i) neg += es.eigenvalues()(i) < 0.0 ? 1 : 0;
  return neg;
}

}  // namespace

TEST_CASE("stage KKT solves match a dense LU and the inertia matches the eigenvalues",
          "[optimal_guidance][kkt]") {
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    const bool indefinite = seed % 3 == 0;
    const bool zero_diag = seed % 2 == 0;
    INFO("seed " << seed << " indefinite " << indefinite << " zero_diag " << zero_diag);
    System sys = MakeSystem(seed, 2 + static_cast<int>(seed % 7), indefinite, zero_diag);
    const int n = sys.layout.Dimension();
    StageKktSolver solver;
    REQUIRE(solver.Analyse(sys.layout, n, static_cast<int>(sys.a.size()), sys.irn.data(), sys.jcn.data()) ==
            StageKktSolver::Status::kOk);
    int neg = -1;
    REQUIRE(solver.Factor(sys.a.data(), neg) == StageKktSolver::Status::kOk);
    CHECK(neg == DenseNegativeEigenvalues(sys.dense));
    std::mt19937 rng(seed + 1000);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) b(i) = u(rng);
    const Eigen::VectorXd ref = sys.dense.partialPivLu().solve(b);
    std::vector<double> x(b.data(), b.data() + n);
    solver.Solve(x.data());
    const Eigen::VectorXd xs = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
    CHECK((sys.dense * xs - b).norm() <= 1e-10 * (1.0 + b.norm()));
    CHECK((xs - ref).norm() <= 1e-8 * (1.0 + ref.norm()));
  }
}

TEST_CASE("the stage KKT solver refuses couplings its layout excludes", "[optimal_guidance][kkt]") {
  System sys = MakeSystem(7, 4, false, false);
  const int n = sys.layout.Dimension();
  // A primal row of stage 0 coupled to one of stage 2.
  sys.irn.push_back(2 * 5 + 1);
  sys.jcn.push_back(0 + 1);
  sys.a.push_back(0.1);
  StageKktSolver solver;
  CHECK(solver.Analyse(sys.layout, n, static_cast<int>(sys.a.size()), sys.irn.data(), sys.jcn.data()) ==
        StageKktSolver::Status::kUnsupported);
  CHECK_THAT(solver.Error(), Catch::Contains("couple stages 0 and 2"));
  int neg = 0;
  CHECK(solver.Factor(sys.a.data(), neg) == StageKktSolver::Status::kUnsupported);  // nothing half-built
  // A dimension that is not the layout's.
  CHECK(solver.Analyse(sys.layout, n + 1, 0, sys.irn.data(), sys.jcn.data()) ==
        StageKktSolver::Status::kUnsupported);
  CHECK_THAT(solver.Error(), Catch::Contains("layout"));
}

TEST_CASE("a singular augmented system is reported, not factorised", "[optimal_guidance][kkt]") {
  System sys = MakeSystem(11, 3, false, false);
  const int n = sys.layout.Dimension();
  // Zero every entry of the arrow row (primal row 15): the matrix is singular.
  const int arrow = 3 * 5 + 1;
  for (std::size_t e = 0; e < sys.a.size(); ++e) {
    if (sys.irn[e] == arrow || sys.jcn[e] == arrow) sys.a[e] = 0.0;
  }
  StageKktSolver solver;
  REQUIRE(solver.Analyse(sys.layout, n, static_cast<int>(sys.a.size()), sys.irn.data(), sys.jcn.data()) ==
          StageKktSolver::Status::kOk);
  int neg = 0;
  CHECK(solver.Factor(sys.a.data(), neg) == StageKktSolver::Status::kSingular);
  // A slack without its positive diagonal is singular too.
  System s2 = MakeSystem(12, 3, false, false);
  for (std::size_t e = 0; e < s2.a.size(); ++e) {
    const int i = s2.irn[e] - 1, j = s2.jcn[e] - 1;
    if (i == j && s2.layout.kind[static_cast<std::size_t>(i)] == Kind::kSlack) s2.a[e] = 0.0;
  }
  REQUIRE(solver.Analyse(s2.layout, s2.layout.Dimension(), static_cast<int>(s2.a.size()), s2.irn.data(),
                         s2.jcn.data()) == StageKktSolver::Status::kOk);
  CHECK(solver.Factor(s2.a.data(), neg) == StageKktSolver::Status::kSingular);
}
