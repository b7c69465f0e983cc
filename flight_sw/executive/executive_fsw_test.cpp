// The executive driving the real FlightSoftware (kinematic stand-in vehicle, synthetic plans), and
// the Ipopt adapter on one real problem.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>

#include "flight_sw/executive/alloc_counter.hpp"
#include "flight_sw/executive/fsw_adapters.hpp"
#include "flight_sw/mvm/target_manager.hpp"
#include "flight_sw/mvm/test_support.hpp"

using namespace fsvf;
using exec::test::CountAllocationsOnThisThread;
using exec::test::CountedAllocations;

namespace {

constexpr TimeNs kPeriod = 10 * kNsPerMs;

// Follows the flight software's last reference exactly; engine running 0.3 s after the start request.
class KinematicVehicle : public exec::FrameSource, public exec::CommandSink {
 public:
  explicit KinematicVehicle(const fsw::FlightSoftware& fsw) : fsw_(fsw) {
    f_.mass_kg = 61.6;
    f_.on_ground = 1;
  }
  bool Poll(msg::SensorFrame& out) override {
    if (!counting_) {
      CountAllocationsOnThisThread(true);
      counting_ = true;
      allocs_at_start_ = CountedAllocations();
    }
    out = f_;
    return true;
  }
  void Send(const msg::ActuatorCommand& c) override {
    if (c.engine == msg::EngineRequest::kStart && f_.engine_state == msg::EngineState::kOff) {
      f_.engine_state = msg::EngineState::kStarting;
      start_ns_ = f_.t_ns;
    }
    if (f_.engine_state == msg::EngineState::kStarting && f_.t_ns - start_ns_ >= 290 * kNsPerMs) {
      f_.engine_state = msg::EngineState::kRunning;
      f_.thrust_min_N = 130;
      f_.thrust_max_N = 900;
      f_.vane_max_rad = 30 * kDegToRad;
    }
    const fsw::FlightLogRow& log = fsw_.LastLog();
    if (log.mode >= 1 && log.mode <= 3) {
      const Vec3 r = log.r_ref_I_m + log.v_ref_I_mps * 0.01;
      for (int i = 0; i < 3; ++i) {
        f_.r_I_m[i] = r[i];
        f_.v_I_mps[i] = log.v_ref_I_mps[i];
      }
      f_.on_ground = 0;
    }
    max_mode_ = std::max<int>(max_mode_, c.mode);
    f_.t_ns += kPeriod;
    ++f_.step;
  }
  std::uint64_t allocs_at_start_ = 0;
  int max_mode_ = -1;

 private:
  const fsw::FlightSoftware& fsw_;
  msg::SensorFrame f_;
  TimeNs start_ns_ = 0;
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
  KinematicVehicle vehicle(fsw);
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
  msg::SensorFrame f;
  f.mass_kg = 61.6;
  f.on_ground = 1;
  TimeNs start_ns = 0;
  std::vector<std::string> reasons;
  std::vector<double> solve_ms;
  int touchdown_step = -1;
  for (int k = 0; k < 20000; ++k) {
    f.t_ns = k * kPeriod;
    f.step = static_cast<std::uint32_t>(k);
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
    if (c.engine == msg::EngineRequest::kStart && f.engine_state == msg::EngineState::kOff) {
      f.engine_state = msg::EngineState::kStarting;
      start_ns = f.t_ns;
    }
    if (f.engine_state == msg::EngineState::kStarting && f.t_ns - start_ns >= 3 * kNsPerSecond - kPeriod) {
      f.engine_state = msg::EngineState::kRunning;
      f.thrust_min_N = 130;
      f.thrust_max_N = 900;
      f.vane_max_rad = 30 * kDegToRad;
    }
    const fsw::FlightLogRow& log = fsw.LastLog();
    if (log.mode >= 1 && log.mode <= 3) {
      Vec3 r = log.r_ref_I_m + log.v_ref_I_mps * 0.01;
      Vec3 v = log.v_ref_I_mps;
      if (r.x() <= 0.0 && log.mode == 3) {
        r.x() = 0.0;
        v.setZero();
        f.on_ground = 1;
        f.touchdown = 1;
        if (touchdown_step < 0) touchdown_step = k;
      } else {
        f.on_ground = 0;
      }
      for (int i = 0; i < 3; ++i) {
        f.r_I_m[i] = r[i];
        f.v_I_mps[i] = v[i];
      }
    }
    if (k > 1000 && fsw.Mode() == mvm::Mode::kEngineOff) break;
  }
  std::string modes;
  for (const fsw::MvmEvent& e : fsw.Events()) {
    if (e.kind == fsw::MvmEventKind::kTransition) modes += std::to_string(e.to_mode) + " ";
  }
  WARN("touchdown at " << touchdown_step * 0.01 << " s at [" << f.r_I_m[0] << ", " << f.r_I_m[1]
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
  REQUIRE(touchdown_step > 0);
  // Landed at the retarget pad abort_west [0, -40, -40] (kinematic vehicle: exactly over it).
  CHECK(std::hypot(f.r_I_m[1] + 40.0, f.r_I_m[2] + 40.0) < 0.2);
  CHECK(fsw.Counters().plans_failed == 0);
  CHECK(reasons.size() >= 3);  // first plan, phase change, retarget
}
