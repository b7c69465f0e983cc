#include "flight_sw/app/progress.hpp"

#include <cmath>

#include <fmt/format.h>

#include "flight_sw/mvm/mode_selector.hpp"

namespace fsvf::app {

std::string ProgressLine::Format(const fsw::FlightLogRow& row) const {
  const auto pad = static_cast<std::size_t>(row.landing_pad);
  std::string where = "pad ?";
  if (row.landing_pad >= 0 && pad < pads_.size()) {
    const Vec3 d = row.r_I_m - pads_[pad].r_I_m;
    const auto tenths = [](double x) {  // as printed, and never "-0.0"
      const double r = std::round(x * 10.0) / 10.0;
      return r == 0.0 ? 0.0 : r;
    };
    where = fmt::format("{:>6.1f} m up, {:>6.1f} m from {}", tenths(d.x()), tenths(std::hypot(d.y(), d.z())),
                        pads_[pad].name);
  }
  const std::string plan = row.active_plan_id == 0 ? "no plan" : fmt::format("plan {}", row.active_plan_id);
  return fmt::format("t {:>6.1f} s  {:<14}  {}  {:>5.1f} m/s  {}", NsToSeconds(row.t_ns),
                     mvm::ModeName(static_cast<mvm::Mode>(row.mode)), where, row.v_I_mps.norm(), plan);
}

void ProgressLine::OnRow(const fsw::FlightLogRow& row) {
  if (out_ == nullptr) return;
  const auto now = std::chrono::steady_clock::now();
  if (printed_ && now - last_ < std::chrono::seconds(1)) return;
  printed_ = true;
  last_ = now;
  if (std::fprintf(out_, "%s\n", Format(row).c_str()) < 0 || std::fflush(out_) != 0) out_ = nullptr;  // reader gone
}

}  // namespace fsvf::app
