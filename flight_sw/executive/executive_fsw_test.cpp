// The executive driving the real FlightSoftware (kinematic stand-in vehicle, synthetic plans), and
// the Ipopt adapter on one real problem.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>

#include "flight_sw/executive/fsw_adapters.hpp"
#include "flight_sw/mvm/target_manager.hpp"
#include "flight_sw/test_support/alloc_counter.hpp"
#include "flight_sw/test_support/flight_sw_fixture.hpp"

using namespace fsvf;
using fsvf::test::CountAllocationsOnThisThread;
using fsvf::test::CountedAllocations;

namespace {

constexpr TimeNs kPeriod = 10 * kNsPerMs;

// The fixtures' kinematic vehicle as the executive's frame source and command sink; engine running
// 0.3 s after the start request. Counting starts with the first frame, on the G&C thread.
class LinkedVehicle : public exec::FrameSource, public exec::CommandSink {
 public:
  LinkedVehicle(const fsw::FlightSoftware& fsw, const fsw::test::KinematicVehicleParams& params)
      : fsw_(fsw), vehicle_(params) {}
  bool Poll(msg::SensorFrame& out) override {
    if (!counting_) {
      CountAllocationsOnThisThread(true);
      counting_ = true;
      allocs_at_start_ = CountedAllocations();
    }
    out = vehicle_.Frame();
    return true;
  }
  void Send(const msg::ActuatorCommand& c) override {
    vehicle_.Advance(c, fsw_.LastLog());
    max_mode_ = std::max<int>(max_mode_, c.mode);
  }
  std::uint64_t allocs_at_start_ = 0;
  int max_mode_ = -1;

 private:
  const fsw::FlightSoftware& fsw_;
  fsw::test::KinematicVehicle vehicle_;
  bool counting_ = false;
};

// Straight line at constant velocity from r0 to rf in 10 s (allocates: it runs on the solver thread).
class LineSolver : public exec::PlanSolver {
 public:
  guidance::PlanResult Solve(const guidance::PlanRequest& req) override {
    guidance::PlanResult r;
    r.id = req.id;
    r.t_apply_ns = req.t_apply_ns;
    r.result.status = guidance::SolveStatus::kSuccess;
    const Vec3 v = (req.problem.rf_I_m - req.problem.r0_I_m) / 10.0;
    for (int i = 0; i <= 10; ++i) {
      guidance::TrajectoryPoint p;
      p.t_s = i;
      p.r_I_m = req.problem.r0_I_m + v * i;
      p.v_I_mps = v;
      p.mass_kg = req.problem.mass_kg;
      p.thrust_I_N = Vec3(p.mass_kg * 9.80665, 0, 0);
      r.result.trajectory.points.push_back(p);
    }
    ++solves_;
    return r;
  }
  std::atomic<int> solves_{0};
};

class NullLog : public exec::LogSink {
 public:
  void Write(std::uint64_t, const fsw::FlightLogRow& row) override {
    ++rows_;
    max_mode_ = std::max<int>(max_mode_, row.mode);
  }
  int rows_ = 0;
  int max_mode_ = -1;
};

}  // namespace

TEST_CASE("Executive with the real FlightSoftware: start, first plan from the solver thread, "
          "takeoff, optimal guidance, with no allocation on the G&C thread",
          "[executive][flight_software][realtime]") {
  VehicleParams v = fsw::test::DtvVehicle();
  v.engine.startup_time_s = 0.3;
  fsw::FlightSwParams p = fsw::test::ThreePadParams();
  p.engine_start_time_ns = 100 * kNsPerMs;
  fsw::FlightSoftware fsw(v, p);
  exec::FlightSoftwareCore core(fsw);
  LinkedVehicle vehicle(fsw, fsw::test::KinematicParamsOf(v, kPeriod));
  LineSolver solver;
  NullLog log;
  exec::ExecutiveParams ep;
  ep.period_ns = kPeriod;
  ep.max_cycles = 250;
  exec::Executive ex(core, vehicle, vehicle, solver, log, ep);
  ex.Start();
  ex.WaitForCycles();
  ex.Stop();
  const exec::ExecutiveStats s = ex.Stats();
  CHECK(s.steps == 250);
  CHECK(solver.solves_ >= 1);
  CHECK(vehicle.max_mode_ == 2);  // reached optimal guidance
  CHECK(log.max_mode_ == 2);
  CHECK(log.rows_ + static_cast<int>(s.log_rows_dropped) == 250);
  CHECK(fsw.Counters().plans_applied >= 1);
  CHECK(CountedAllocations() - vehicle.allocs_at_start_ == 0);
}

TEST_CASE("OptimalPlanSolver solves the target manager's first plan with Ipopt",
          "[executive][ipopt]") {
  const fsw::FlightSwParams p = fsw::test::ThreePadParams();
  mvm::TargetManager tm(fsw::test::DtvVehicle(), p);
  const mvm::PlanSpec spec = tm.FirstPlan(0, 61.6, gnc::EngineLimits{130, 900, 0.5});
  exec::OptimalPlanSolver solver(p.guidance.solver);
  guidance::PlanRequest req;
  req.id = 7;
  req.t_apply_ns = spec.t_apply_ns;
  req.problem = spec.problem;
  const guidance::PlanResult r = solver.Solve(req);
  INFO(guidance::ToString(r.result.status) << " " << r.result.message << " iterations "
                                           << r.result.iterations << " " << r.result.solve_ms
                                           << " ms");
  CHECK(r.id == 7);
  REQUIRE(guidance::IsFlyable(r.result.status));
  REQUIRE(r.result.trajectory.points.size() >= 2);
  CHECK((r.result.trajectory.points.front().r_I_m - spec.problem.r0_I_m).norm() < 1e-6);
  CHECK((r.result.trajectory.points.back().r_I_m - spec.problem.rf_I_m).lpNorm<Eigen::Infinity>() <=
        spec.problem.r_tol_m + 1e-6);
  WARN("first plan: " << r.result.iterations << " iterations, " << r.result.solve_ms << " ms, tf "
                      << r.result.tf_s << " s, fuel " << r.result.fuel_kg << " kg");
}

TEST_CASE("FES-style synchronous flight with real Ipopt plans: every mission phase is flown on a "
          "kinematic vehicle",
          "[executive][ipopt][flight_software]") {
  fsw::FlightSwParams p = fsw::test::ThreePadParams();
  p.targets.retargets = {{SecondsToNs(15.0), 2}};  // early in the descent, high above the cone
  p.guidance.solver.deadline_s = 5.0;  // wall-clock deadlines do not belong in a deterministic run
  fsw::FlightSoftware fsw(fsw::test::DtvVehicle(), p);
  exec::OptimalPlanSolver solver(p.guidance.solver);
  fsw::test::KinematicVehicle vehicle;
  const msg::SensorFrame& f = vehicle.Frame();
  std::vector<std::string> reasons;
  std::vector<double> solve_ms;
  for (int k = 0; k < 20000; ++k) {
    while (fsw.WaitingForPlanAt(f.t_ns)) {
      auto req = fsw.TakePlanRequest();
      if (!req) break;
      reasons.emplace_back(req->reason);
      guidance::PlanResult r = solver.Solve(*req);
      solve_ms.push_back(r.result.solve_ms);
      reasons.back() += std::string("/") + guidance::ToString(r.result.status) + "/" +
                        guidance::ToString(r.result.kind) + "/" +
                        std::to_string(r.result.iterations) + "it";
      fsw.OfferPlanResult(std::move(r));
    }
    const msg::ActuatorCommand c = fsw.Step(f);
    vehicle.Advance(c, fsw.LastLog());
    if (k > 1000 && fsw.Mode() == mvm::Mode::kEngineOff) break;
  }
  std::string modes;
  for (const fsw::MvmEvent& e : fsw.Events()) {
    if (e.kind == fsw::MvmEventKind::kTransition) modes += std::to_string(e.to_mode) + " ";
  }
  const TimeNs touchdown_ns = vehicle.TouchdownTime();
  WARN("touchdown at " << NsToSeconds(touchdown_ns) << " s at [" << f.r_I_m[0] << ", " << f.r_I_m[1]
                        << ", " << f.r_I_m[2] << "]");
  for (const fsw::MvmEvent& e : fsw.Events()) {
    std::string line;
    fsw::AppendEventCsv(e, line);
    UNSCOPED_INFO(line);
  }
  std::string rs;
  for (std::size_t i = 0; i < reasons.size(); ++i) {
    rs += reasons[i] + "(" + std::to_string(solve_ms[i]) + " ms) ";
  }
  INFO("modes " << modes << " plans " << rs);
  WARN("plans: " << rs);
  CHECK(modes == "0 1 2 3 4 -1 ");
  REQUIRE(touchdown_ns > 0);
  // Landed at the retarget pad abort_west [0, -40, -40] (kinematic vehicle: exactly over it).
  CHECK(std::hypot(f.r_I_m[1] + 40.0, f.r_I_m[2] + 40.0) < 0.2);
  CHECK(fsw.Counters().plans_failed == 0);
  CHECK(reasons.size() >= 3);  // first plan, phase change, retarget
}
