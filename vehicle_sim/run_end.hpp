#pragma once
// When a closed-loop run is over, decided the same way by the FES and the SVF vehicle_sim (so both
// fly exactly the same number of periods): the mission duration is reached, or the engine has run and
// is off again with the flight software in mode -1 (shutdown after idle) for `linger_ns`.
#include "common/msg/messages.hpp"
#include "common/time/time.hpp"

namespace fsvf::vsim {

class RunEndDetector {
 public:
  RunEndDetector(TimeNs duration_ns, TimeNs linger_ns) : duration_ns_(duration_ns), linger_ns_(linger_ns) {}

  /// Call after each Advance with the simulator time, engine state and the command's mode.
  [[nodiscard]] bool Update(TimeNs now_ns, msg::EngineState engine, int cmd_mode) {
    const bool engine_on = engine != msg::EngineState::kOff;
    engine_ever_on_ |= engine_on;
    if (engine_ever_on_ && !engine_on && cmd_mode == -1) {
      if (off_since_ns_ < 0) off_since_ns_ = now_ns;
      if (now_ns - off_since_ns_ >= linger_ns_) return true;
    } else {
      off_since_ns_ = -1;
    }
    return now_ns >= duration_ns_;
  }

 private:
  TimeNs duration_ns_;
  TimeNs linger_ns_;
  TimeNs off_since_ns_ = -1;
  bool engine_ever_on_ = false;
};

}  // namespace fsvf::vsim
