#pragma once
// FNV-1a digest of a message stream, field by field (padding bytes are not part of a message).
// FES and SVF both digest every ActuatorCommand they produce: equal digests = identical streams.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "common/msg/messages.hpp"

namespace fsvf::msg {

class StreamDigest {
 public:
  template <typename T>
  void Add(const T& v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (unsigned char c : b) h_ = (h_ ^ c) * 0x100000001b3ULL;
  }
  void Add(const ActuatorCommand& c) {
    Add(c.t_ns);
    Add(c.thrust_cmd_N);
    Add(c.vane_pitch_rad);
    Add(c.vane_yaw_rad);
    Add(c.vane_roll_rad);
    Add(static_cast<std::uint8_t>(c.engine));
    Add(c.mode);
    Add(c.step);
    ++count_;
  }
  [[nodiscard]] std::uint64_t Value() const { return h_; }
  [[nodiscard]] std::uint64_t Count() const { return count_; }
  [[nodiscard]] std::string Hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
    return buf;
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
  std::uint64_t count_ = 0;
};

}  // namespace fsvf::msg
