#include "vehicle_sim/open_loop.hpp"

#include <algorithm>

namespace fsvf::vsim {

msg::ActuatorCommand OpenLoopCommand(const OpenLoopParams& p, TimeNs t_ns,
                                     msg::EngineState engine_state) {
  msg::ActuatorCommand c;
  c.t_ns = t_ns;
  const double t = NsToSeconds(t_ns);
  if (p.shutdown_s >= 0.0 && t >= p.shutdown_s) {
    c.engine = msg::EngineRequest::kShutdown;
  } else if (t >= p.engine_start_s && engine_state == msg::EngineState::kOff) {
    c.engine = msg::EngineRequest::kStart;
  }
  if (p.profile.empty()) return c;
  OpenLoopPoint pt = p.profile.front();
  if (t >= p.profile.back().t_s) {
    pt = p.profile.back();
  } else if (t > p.profile.front().t_s) {
    const auto it = std::upper_bound(p.profile.begin(), p.profile.end(), t,
                                     [](double tt, const OpenLoopPoint& q) { return tt < q.t_s; });
    const OpenLoopPoint& b = *it;
    const OpenLoopPoint& a = *(it - 1);
    const double s = (t - a.t_s) / (b.t_s - a.t_s);
    pt.thrust_N = a.thrust_N + s * (b.thrust_N - a.thrust_N);
    pt.vane_pitch_rad = a.vane_pitch_rad + s * (b.vane_pitch_rad - a.vane_pitch_rad);
    pt.vane_yaw_rad = a.vane_yaw_rad + s * (b.vane_yaw_rad - a.vane_yaw_rad);
    pt.vane_roll_rad = a.vane_roll_rad + s * (b.vane_roll_rad - a.vane_roll_rad);
  }
  c.thrust_cmd_N = pt.thrust_N;
  c.vane_pitch_rad = pt.vane_pitch_rad;
  c.vane_yaw_rad = pt.vane_yaw_rad;
  c.vane_roll_rad = pt.vane_roll_rad;
  return c;
}

}  // namespace fsvf::vsim
