#pragma once
// Thin adapter: plugs StageKktSolver into Ipopt 3.11 as its "ma27" linear solver.
//
// Debian's Ipopt carries the HSL loader, whose public LSL_setMA27 (coin/HSLLoader.h) takes the four
// MA27 entry points. Ipopt's own Ma27TSolverInterface then drives them: MA27AD once per structure
// (Analyse), MA27BD per matrix (Factor, inertia in INFO(15)), MA27CD per right-hand side (Solve).
// Everything lives in the solver object, not in Ipopt's MA27 work arrays, so Ipopt is asked for
// almost none. The solver for a call is chosen by the system's dimension among the layouts of the
// active ScopedStageSolver on this thread (the main problem and Ipopt's restoration problem).
#include <string>
#include <vector>

#include "flight_sw/guidance/optimal/stage_kkt_solver.hpp"

namespace fsvf::guidance {

/// Registers the MA27 entry points with Ipopt's loader (idempotent, process-wide).
void InstallStageSolverAsMa27();

/// Binds layouts to this thread's MA27 calls for its lifetime (one Ipopt solve).
class ScopedStageSolver {
 public:
  explicit ScopedStageSolver(std::vector<KktLayout> layouts);
  ~ScopedStageSolver();
  ScopedStageSolver(const ScopedStageSolver&) = delete;
  ScopedStageSolver& operator=(const ScopedStageSolver&) = delete;

  /// True when Ipopt handed over a system no layout fits (the caller falls back to MUMPS).
  [[nodiscard]] bool Unsupported() const { return unsupported_; }
  [[nodiscard]] const std::string& Error() const { return error_; }
  [[nodiscard]] int Factorizations() const { return factorizations_; }

  // Used by the MA27 entry points: the solver and layout of dimension n (nullptr if none).
  StageKktSolver* Find(int n, const KktLayout** layout);
  void MarkUnsupported(std::string why);
  void CountFactorization() { ++factorizations_; }

 private:
  std::vector<KktLayout> layouts_;
  std::vector<StageKktSolver> solvers_;
  ScopedStageSolver* previous_ = nullptr;
  bool unsupported_ = false;
  int factorizations_ = 0;
  std::string error_;
};

}  // namespace fsvf::guidance
