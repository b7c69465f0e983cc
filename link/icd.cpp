#include "link/icd.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "link/frame_codec.hpp"
#include "link/schema.hpp"

namespace fsvf::link {
namespace {

std::size_t FrameBytes(const MessageDesc& m) { return kFrameOverhead + PayloadSize(m); }

std::string Range(const FieldDesc& f) {
  if (f.type == FieldType::kF64) return "IEEE 754 bits";
  if (f.min == std::numeric_limits<std::int64_t>::min()) return "any";
  return fmt::format("{}..{}", f.min, f.max);
}

}  // namespace

std::string IcdGenerated() {
  std::string s = std::string(kIcdBegin) + "\n\n";
  s += fmt::format("Frame format version {}, schema hash `{:#010x}`.\n\n", kFrameVersion, SchemaHash());
  s += "| message | id | version | payload [B] | frame [B] | hash |\n|---|---|---|---|---|---|\n";
  for (const MessageDesc& m : kMessages) {
    s += fmt::format("| {} | {} | {} | {} | {} | `{:#010x}` |\n", m.name, static_cast<int>(m.id), m.version,
                     PayloadSize(m), FrameBytes(m), MessageHash(m));
  }
  for (const MessageDesc& m : kMessages) {
    s += fmt::format("\n### {} (id {}, version {}, {} payload bytes)\n\n", m.name, static_cast<int>(m.id),
                     m.version, PayloadSize(m));
    s += "| offset | field | type | count | unit | frame | valid | meaning |\n|---|---|---|---|---|---|---|---|\n";
    std::size_t off = 0;
    for (const FieldDesc& f : m.fields) {
      s += fmt::format("| {} | `{}` | {} | {} | {} | {} | {} | {} |\n", off, f.name, TypeName(f.type), f.count,
                       f.unit, f.frame, Range(f), f.meaning);
      off += WireSize(f.type) * f.count;
    }
  }
  // Link budget: 8N1 is 10 bits on the wire per byte.
  const std::size_t down = FrameBytes(DescOf<msg::SensorFrame>());
  const std::size_t up = FrameBytes(DescOf<msg::ActuatorCommand>());
  s += fmt::format(
      "\n### Link budget (8N1: 10 bits per byte; one SensorFrame down, one ActuatorCommand up per period)\n\n"
      "Per period: {} B down (vehicle_sim -> flight_sw), {} B up. Load = bytes x rate x 10 / baud, per "
      "direction (full duplex). Lockstep round trip = both frames on the wire one after the other.\n\n",
      down, up);
  s += "| baud | rate [Hz] | period [ms] | down load | up load | SensorFrame on wire [ms] | lockstep wire time / period | real time | lockstep |\n";
  s += "|---|---|---|---|---|---|---|---|---|\n";
  // Supported = at most half the capacity (or half the period) used: room for retries of the OS,
  // jitter and the G&C computation between frame and command in lockstep.
  auto verdict = [](double used) {
    return used <= 0.5 ? "yes" : used < 1.0 ? "marginal (< 50 % margin)" : "no";
  };
  for (const double baud : {115200.0, 460800.0, 921600.0}) {
    for (const double hz : {50.0, 100.0, 200.0, 250.0}) {
      const double bytes_per_s = baud / 10.0;
      const double load_down = static_cast<double>(down) * hz / bytes_per_s;
      const double load_up = static_cast<double>(up) * hz / bytes_per_s;
      const double t_down_ms = static_cast<double>(down) / bytes_per_s * 1e3;
      const double t_rt = static_cast<double>(down + up) / bytes_per_s * hz;  // fraction of the period
      s += fmt::format("| {:.0f} | {:.0f} | {:.1f} | {:.1f} % | {:.1f} % | {:.2f} | {:.1f} % | {} | {} |\n", baud,
                       hz, 1e3 / hz, 100.0 * load_down, 100.0 * load_up, t_down_ms, 100.0 * t_rt,
                       verdict(std::max(load_down, load_up)), verdict(t_rt));
    }
  }
  s += "\n" + std::string(kIcdEnd) + "\n";
  return s;
}

}  // namespace fsvf::link
