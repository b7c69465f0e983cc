#include "vehicle_sim/sim_mission.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "common/math/rotation.hpp"


namespace fsvf {
namespace {

Vec3 DegToRad(const Vec3& v) { return v * kDegToRad; }

void ParseIntegrator(ConfigNode& n, IntegratorParams& p) {
  p.method = n.Choice("method", {"adams", "bdf"}, p.method);
  p.rel_tol = n.Number("rel_tol", p.rel_tol, Range{0.0, 1e-1, true, false});
  p.abs_tol = n.Number("abs_tol", p.abs_tol, Range{0.0, 1e-1, true, false});
  p.max_step_s = n.Number("max_step_s", p.max_step_s, Range::NonNegative());
  p.max_order = n.Integer("max_order", p.max_order, Range::Between(0, 12));
  p.max_num_steps = n.Integer("max_num_steps", p.max_num_steps, Range::Between(10, 1e7));
  p.max_nonlin_iters = n.Integer("max_nonlin_iters", p.max_nonlin_iters, Range::Between(1, 10));
  p.nonlin_conv_coef = n.Number("nonlin_conv_coef", p.nonlin_conv_coef, Range{0.0, 1.0, true, true});
  p.init_step_from_last = n.Bool("init_step_from_last", p.init_step_from_last);
  if (p.method == "bdf" && p.max_order > 5) n.Fail("max_order", "BDF order is at most 5");
  n.Finish();
}

void ParseInitial(ConfigNode& n, InitialStateParams& p) {
  p.r_given = n.Has("r_I_m");
  p.r_I_m = n.Vector3("r_I_m", p.r_I_m);
  if (p.r_I_m[0] < 0.0) n.Fail("r_I_m", "Up component below the ground (must be >= 0)");
  p.v_I_mps = n.Vector3("v_I_mps", p.v_I_mps);
  if (n.Has("q_BI")) {
    if (n.Has("heading_deg")) n.Fail("heading_deg", "q_BI is given too: give one of them");
    const std::vector<double> q = n.Numbers("q_BI", Range::Between(-1.0, 1.0));
    if (q.size() != 4) n.Fail("q_BI", "expected 4 numbers [q0, q1, q2, q3] (scalar first)");
    const Quat qq(q[0], q[1], q[2], q[3]);
    if (qq.norm() < 0.5) n.Fail("q_BI", "not a unit quaternion");
    p.q_BI = qq.normalized();
  } else if (n.Has("heading_deg")) {
    // Upright, turned about the vertical I_x (= x_B when upright): positive turns East towards North.
    p.heading_rad = n.Number("heading_deg", Range::Between(-360.0, 360.0)) * kDegToRad;
    p.q_BI = QuatFromAxisAngle(Vec3(1.0, 0.0, 0.0), p.heading_rad);
  }
  p.w_B_radps = DegToRad(n.Vector3("w_B_degps", Vec3::Zero()));
  p.mass_kg = n.Number("mass_kg", 0.0, Range::NonNegative());
  p.engine_running = n.Choice("engine_state", {"off", "running"}, "off") == "running";
  p.thrust_N = n.Number("thrust_N", 0.0, Range::NonNegative());
  n.Finish();
}

void ParseEnvironment(ConfigNode& n, EnvironmentParams& p) {
  p.gravity_mps2 = n.Number("gravity_mps2", p.gravity_mps2, Range::Between(0.0, 30.0));
  if (auto atm = n.OptionalChild("atmosphere")) {
    p.atmosphere.pad_altitude_m = atm->Number("pad_altitude_m", 0.0, Range::Between(-400.0, 10000.0));
    p.atmosphere.temperature_offset_K =
        atm->Number("temperature_offset_K", 0.0, Range::Between(-60.0, 60.0));
    atm->Finish();
  }
  if (auto wind = n.OptionalChild("wind")) {
    p.wind.steady_I_mps = wind->Vector3("steady_I_mps", Vec3::Zero(), Range::Between(-60.0, 60.0));
    for (ConfigNode& g : wind->List("gusts")) {
      GustParams gust;
      gust.start_s = g.Number("start_s", Range::NonNegative());
      gust.duration_s = g.Number("duration_s", Range::Positive());
      gust.speed_mps = g.Number("speed_mps", Range::Between(0.0, 60.0));
      const Vec3 dir = g.Vector3("towards_I");
      if (dir.norm() < 1e-9) g.Fail("towards_I", "direction must not be the zero vector");
      gust.towards_I = dir.normalized();
      gust.shape = g.Choice("shape", {"step", "one_minus_cos"}, "step") == "step"
                       ? GustShape::kStep
                       : GustShape::kOneMinusCos;
      gust.ramp_s = g.Number("ramp_s", 0.0, Range::NonNegative());
      if (2.0 * gust.ramp_s > gust.duration_s) g.Fail("ramp_s", "ramps longer than half the gust");
      if (gust.shape == GustShape::kOneMinusCos && gust.ramp_s <= 0.0) {
        g.Fail("ramp_s", "one_minus_cos gust needs ramp_s > 0");
      }
      g.Finish();
      p.wind.gusts.push_back(gust);
    }
    if (auto turb = wind->OptionalChild("turbulence")) {
      p.wind.turbulence.enabled = turb->Bool("enabled", true);
      p.wind.turbulence.wind_speed_20ft_mps =
          turb->Number("wind_speed_20ft_mps", Range::Between(0.0, 40.0));
      p.wind.turbulence.airspeed_min_mps =
          turb->Number("airspeed_min_mps", 5.0, Range{0.0, 100.0, true, false});
      turb->Finish();
    }
    wind->Finish();
  }
  n.Finish();
}

void ParseSensors(ConfigNode& n, SensorParams& p) {
  const Range nn = Range::NonNegative();
  p.position_noise_m = n.Number("position_noise_m", 0.0, nn);
  p.position_bias_m = n.Vector3("position_bias_m", Vec3::Zero());
  p.velocity_noise_mps = n.Number("velocity_noise_mps", 0.0, nn);
  p.velocity_bias_mps = n.Vector3("velocity_bias_mps", Vec3::Zero());
  p.attitude_noise_rad = n.Number("attitude_noise_deg", 0.0, nn) * kDegToRad;
  p.attitude_bias_rad = DegToRad(n.Vector3("attitude_bias_deg", Vec3::Zero(), Range::Between(-10, 10)));
  p.rate_noise_radps = n.Number("rate_noise_degps", 0.0, nn) * kDegToRad;
  p.rate_bias_radps = DegToRad(n.Vector3("rate_bias_degps", Vec3::Zero()));
  p.mass_noise_kg = n.Number("mass_noise_kg", 0.0, nn);
  p.mass_bias_kg = n.Number("mass_bias_kg", 0.0, Range::Any());
  p.thrust_noise_N = n.Number("thrust_noise_N", 0.0, nn);
  p.thrust_bias_N = n.Number("thrust_bias_N", 0.0, Range::Any());
  n.Finish();
}

FaultParams ParseFault(ConfigNode& f, const VehicleParams& vehicle, int& engine_outs) {
  FaultParams p;
  const std::string type =
      f.Choice("type", {"thrust_range", "vane_range", "thrust_efficiency", "engine_out"});
  p.t_s = f.Number("t_s", Range::NonNegative());
  if (type == "thrust_range") {
    p.type = FaultType::kThrustRange;
    p.thrust_min_N = f.Number("thrust_min_N", Range::NonNegative());
    p.thrust_max_N = f.Number("thrust_max_N", Range::Positive());
    if (p.thrust_min_N >= p.thrust_max_N) f.Fail("thrust_min_N", "must be below thrust_max_N");
  } else if (type == "vane_range") {
    p.type = FaultType::kVaneRange;
    p.vane_max_rad = f.Number("vane_max_deg", Range::Between(0.0, 60.0)) * kDegToRad;
  } else if (type == "thrust_efficiency") {
    p.type = FaultType::kThrustEfficiency;
    p.efficiency = f.Number("efficiency", Range{0.0, 1.0, true, false});
  } else {
    p.type = FaultType::kEngineOut;
    const int n = vehicle.engine.engine_count;
    if (n <= 1) {
      f.Fail("type", "engine_out needs a vehicle with engine_count > 1 ('" + vehicle.name +
                         "' has " + std::to_string(n) + ")");
    }
    if (++engine_outs > n - 1) {
      f.Fail("type", "more engine_out faults than engines that can stop (" + std::to_string(n) +
                         " engines, at most " + std::to_string(n - 1) + ")");
    }
  }
  f.Finish();
  return p;
}

void ParseDispersions(ConfigNode n, const VehicleParams& vehicle, DispersionParams& d) {
  const Range scale{0.0, 10.0, true, false};  // (0, 10]: a zero would remove the term
  d.drag_scale = n.Number("drag_scale", 1.0, Range::Between(0.0, 10.0));
  d.cd_axial_scale = n.Number("cd_axial_scale", 1.0, Range::Between(0.0, 10.0));
  d.cd_lateral_scale = n.Number("cd_lateral_scale", 1.0, Range::Between(0.0, 10.0));
  d.cop_offset_m = n.Number("cop_offset_m", 0.0, Range::Between(-1.0, 1.0));
  d.com_offset_m = n.Number("com_offset_m", 0.0, Range::Between(-0.5, 0.5));
  if (vehicle.engine.lever_thrust_m + d.com_offset_m <= 0.0) {
    n.Fail("com_offset_m", "moves the CoM to or below the vane hinge line (l_T = " +
                               FormatShortest(vehicle.engine.lever_thrust_m) + " m)");
  }
  d.inertia_scale = n.Number("inertia_scale", 1.0, scale);
  d.engine_tau_scale = n.Number("engine_tau_scale", 1.0, scale);
  d.thrust_efficiency = n.Number("thrust_efficiency", 1.0, Range{0.0, 1.2, true, false});
  d.tsfc_scale = n.Number("tsfc_scale", 1.0, scale);
  d.vane_tau_scale = n.Number("vane_tau_scale", 1.0, scale);
  d.sensor_noise_scale = n.Number("sensor_noise_scale", 1.0, Range::Between(0.0, 100.0));
  d.sensor_bias_scale = n.Number("sensor_bias_scale", 1.0, Range::Between(0.0, 100.0));
  n.Finish();
}

void ParseOpenLoop(ConfigNode& n, OpenLoopParams& p) {
  p.present = true;
  p.engine_start_s = n.Number("engine_start_s", Range::NonNegative());
  p.shutdown_s = n.Number("shutdown_s", -1.0, Range::Any());
  double t_prev = -1.0;
  for (ConfigNode& pt : n.List("profile", true)) {
    OpenLoopPoint o;
    o.t_s = pt.Number("t_s", Range::NonNegative());
    if (o.t_s <= t_prev) pt.Fail("t_s", "profile times must increase strictly");
    t_prev = o.t_s;
    o.thrust_N = pt.Number("thrust_N", Range::NonNegative());
    o.vane_pitch_rad = pt.Number("vane_pitch_deg", 0.0, Range::Between(-60, 60)) * kDegToRad;
    o.vane_yaw_rad = pt.Number("vane_yaw_deg", 0.0, Range::Between(-60, 60)) * kDegToRad;
    o.vane_roll_rad = pt.Number("vane_roll_deg", 0.0, Range::Between(-60, 60)) * kDegToRad;
    pt.Finish();
    p.profile.push_back(o);
  }
  n.Finish();
}

}  // namespace

SimMissionParams ParseSimMission(ConfigNode& root, const MissionHeader& header,
                                 const VehicleParams& vehicle) {
  SimMissionParams m;
  m.header = header;
  if (auto integ = root.OptionalChild("integrator")) ParseIntegrator(*integ, m.integrator);

  m.touchdown_pad = root.String("touchdown_pad", header.FindPad("landing") ? "landing" : header.pads[0].name);
  if (header.FindPad(m.touchdown_pad) == nullptr) {
    root.Fail("touchdown_pad", "no pad named '" + m.touchdown_pad + "'");
  }
  m.initial.r_I_m = header.pads[0].r_I_m;
  if (auto init = root.OptionalChild("initial")) ParseInitial(*init, m.initial);
  if (auto env = root.OptionalChild("environment")) ParseEnvironment(*env, m.environment);
  if (auto sens = root.OptionalChild("sensors")) ParseSensors(*sens, m.sensors);
  int engine_outs = 0;
  for (ConfigNode& f : root.List("faults")) m.faults.push_back(ParseFault(f, vehicle, engine_outs));
  std::stable_sort(m.faults.begin(), m.faults.end(),
                   [](const FaultParams& a, const FaultParams& b) { return a.t_s < b.t_s; });
  // Section: every dispersion the run used is in config.resolved.yaml, defaults included.
  ParseDispersions(root.Section("dispersions"), vehicle, m.dispersions);
  if (auto ol = root.OptionalChild("open_loop")) ParseOpenLoop(*ol, m.open_loop);
  root.Ignore("flight_sw");
  root.Ignore("pass_criteria");
  root.Finish();
  return m;
}

LoadedMission LoadSimMission(const std::string& mission_path, const std::string& vehicle_override,
                             const std::vector<ConfigOverride>& overrides) {
  MissionDocument doc = LoadMissionDocument(mission_path, vehicle_override, overrides);
  SimMissionParams mission = ParseSimMission(doc.root, doc.header, doc.vehicle);
  return LoadedMission{doc.vehicle, std::move(mission), doc.vehicle_root, doc.root, mission_path};
}

}  // namespace fsvf
