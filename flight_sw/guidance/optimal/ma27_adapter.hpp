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

/// The stage solvers of one OptimalGuidance (the problem's and the restoration problem's), kept across
/// solves so their storage is reused while the NLP structure stays the same.
class StageSolverSet {
 public:
  /// Installs the layouts of the next solve; keeps the solvers' storage if they are unchanged.
  void SetLayouts(std::vector<KktLayout> layouts);
  /// Clears the per-solve fallback flag.
  void BeginSolve();

  /// True when Ipopt handed over a system no layout fits (the caller falls back to MUMPS).
  [[nodiscard]] bool Unsupported() const { return unsupported_; }
  [[nodiscard]] const std::string& Error() const { return error_; }

  // Used by the MA27 entry points: the solver and layout of dimension n (nullptr if none).
  StageKktSolver* Find(int n, const KktLayout** layout);
  void MarkUnsupported(std::string why);

 private:
  std::vector<KktLayout> layouts_;
  std::vector<StageKktSolver> solvers_;
  bool unsupported_ = false;
  std::string error_;
};

/// Routes this thread's MA27 calls to `set` for its lifetime (one Ipopt solve).
class ScopedMa27Binding {
 public:
  explicit ScopedMa27Binding(StageSolverSet& set);
  ~ScopedMa27Binding();
  ScopedMa27Binding(const ScopedMa27Binding&) = delete;
  ScopedMa27Binding& operator=(const ScopedMa27Binding&) = delete;

 private:
  StageSolverSet* previous_;
};

}  // namespace fsvf::guidance
