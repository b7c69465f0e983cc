#include "flight_sw/guidance/optimal/ma27_adapter.hpp"

#include <algorithm>
#include <mutex>
#include <utility>

#include <coin/HSLLoader.h>

namespace fsvf::guidance {
namespace {

thread_local StageSolverSet* g_active = nullptr;

// MA27's INFO(1) codes that Ipopt's Ma27TSolverInterface acts on.
constexpr ipfint kInfoSingular = 3;  // -> SYMSOLVER_SINGULAR (Ipopt then regularises)
constexpr ipfint kInfoFatal = -99;   // -> SYMSOLVER_FATAL_ERROR

void ClearInfo(ipfint* info) { std::fill(info, info + 20, 0); }

extern "C" void StageMa27id(ipfint* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
}

extern "C" void StageMa27ad(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn, ipfint* /*iw*/,
                            ipfint* /*liw*/, ipfint* /*ikeep*/, ipfint* /*iw1*/, ipfint* nsteps,
                            ipfint* /*iflag*/, ipfint* /*icntl*/, double* /*cntl*/, ipfint* info,
                            double* ops) {
  ClearInfo(info);
  *nsteps = 1;
  *ops = 0.0;
  if (g_active == nullptr) {
    info[0] = kInfoFatal;
    return;
  }
  const KktLayout* layout = nullptr;
  StageKktSolver* s = g_active->Find(*n, &layout);
  if (s == nullptr) {
    g_active->MarkUnsupported("no stage layout has dimension " + std::to_string(*n));
    info[0] = kInfoFatal;
    return;
  }
  if (s->Analyse(*layout, *n, *nz, irn, icn) != StageKktSolver::Status::kOk) {
    g_active->MarkUnsupported(s->Error());
    info[0] = kInfoFatal;
    return;
  }
  info[4] = 1;  // LA and LIW wanted: the factors live in the solver object, not in Ipopt's arrays
  info[5] = 1;
}

extern "C" void StageMa27bd(ipfint* n, ipfint* /*nz*/, const ipfint* /*irn*/, const ipfint* /*icn*/,
                            double* a, ipfint* /*la*/, ipfint* /*iw*/, ipfint* /*liw*/, ipfint* /*ikeep*/,
                            ipfint* /*nsteps*/, ipfint* maxfrt, ipfint* /*iw1*/, ipfint* /*icntl*/,
                            double* /*cntl*/, ipfint* info) {
  ClearInfo(info);
  *maxfrt = 1;
  const KktLayout* layout = nullptr;
  StageKktSolver* s = g_active != nullptr ? g_active->Find(*n, &layout) : nullptr;
  if (s == nullptr) {  // (a solver whose Analyse failed refuses Factor itself)
    info[0] = kInfoFatal;
    return;
  }
  int neg = 0;
  switch (s->Factor(a, neg)) {
    case StageKktSolver::Status::kOk: info[14] = neg; break;
    case StageKktSolver::Status::kSingular: info[0] = kInfoSingular; break;
    case StageKktSolver::Status::kUnsupported: info[0] = kInfoFatal; break;
  }
}

extern "C" void StageMa27cd(ipfint* n, double* /*a*/, ipfint* /*la*/, ipfint* /*iw*/, ipfint* /*liw*/,
                            double* /*w*/, ipfint* /*maxfrt*/, double* rhs, ipfint* /*iw1*/,
                            ipfint* /*nsteps*/, ipfint* /*icntl*/, double* /*cntl*/) {
  const KktLayout* layout = nullptr;
  StageKktSolver* s = g_active != nullptr ? g_active->Find(*n, &layout) : nullptr;
  if (s != nullptr) s->Solve(rhs);
}

}  // namespace

void InstallStageSolverAsMa27() {
  static std::once_flag once;
  std::call_once(once, [] { LSL_setMA27(&StageMa27ad, &StageMa27bd, &StageMa27cd, &StageMa27id); });
}

void StageSolverSet::SetLayouts(std::vector<KktLayout> layouts) {
  bool same = layouts.size() == layouts_.size();
  for (std::size_t i = 0; same && i < layouts.size(); ++i) same = layouts[i] == layouts_[i];
  if (same) return;
  layouts_ = std::move(layouts);
  solvers_.assign(layouts_.size(), StageKktSolver{});
}

void StageSolverSet::BeginSolve() {
  unsupported_ = false;
  error_.clear();
}

StageKktSolver* StageSolverSet::Find(int n, const KktLayout** layout) {
  for (std::size_t i = 0; i < layouts_.size(); ++i) {
    if (layouts_[i].Dimension() == n) {
      *layout = &layouts_[i];
      return &solvers_[i];
    }
  }
  return nullptr;
}

void StageSolverSet::MarkUnsupported(std::string why) {
  if (!unsupported_) error_ = std::move(why);
  unsupported_ = true;
}

ScopedMa27Binding::ScopedMa27Binding(StageSolverSet& set) : previous_(g_active) { g_active = &set; }

ScopedMa27Binding::~ScopedMa27Binding() { g_active = previous_; }

}  // namespace fsvf::guidance
