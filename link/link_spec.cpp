#include "link/link_spec.hpp"

#include <algorithm>
#include <array>
#include <charconv>

#include <fmt/format.h>

#include "common/config/config_node.hpp"

namespace fsvf::link {
namespace {

constexpr std::array<std::uint32_t, 14> kBauds = {9600,   19200,   38400,   57600,   115200,
                                                  230400, 460800,  500000,  576000,  921600,
                                                  1000000, 1500000, 2000000, 3000000};

[[noreturn]] void Fail(std::string_view text, const std::string& why) {
  throw ConfigError(fmt::format("--link '{}': {}", text, why));
}

std::uint32_t ToUint(std::string_view text, std::string_view s, const char* what, std::uint32_t lo,
                     std::uint32_t hi) {
  std::uint32_t v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size() || v < lo || v > hi) {
    Fail(text, fmt::format("{} '{}' is not an integer in {}..{}", what, s, lo, hi));
  }
  return v;
}

}  // namespace

LinkSpec ParseLinkSpec(std::string_view text, Role role) {
  LinkSpec spec;
  spec.text = std::string(text);
  constexpr std::string_view kUdp = "udp://";
  constexpr std::string_view kSerial = "serial:";
  constexpr std::string_view kPty = "pty";
  if (text.starts_with(kUdp)) {
    spec.kind = LinkKind::kUdp;
    std::string_view rest = text.substr(kUdp.size());
    const auto c1 = rest.find(':');
    if (c1 == std::string_view::npos || c1 == 0) {
      Fail(text, "expected udp://HOST:LOCALPORT:REMOTEPORT or udp://HOST:PORT");
    }
    spec.host = std::string(rest.substr(0, c1));
    if (spec.host != "localhost" &&
        std::count(spec.host.begin(), spec.host.end(), '.') != 3) {
      Fail(text, fmt::format("host '{}' is not an IPv4 address or localhost", spec.host));
    }
    rest = rest.substr(c1 + 1);
    const auto c2 = rest.find(':');
    if (c2 == std::string_view::npos) {
      const auto port = static_cast<std::uint16_t>(ToUint(text, rest, "port", 1, 65534));
      spec.local_port = role == Role::kVehicleSim ? port : static_cast<std::uint16_t>(port + 1);
      spec.remote_port = role == Role::kVehicleSim ? static_cast<std::uint16_t>(port + 1) : port;
    } else {
      spec.local_port = static_cast<std::uint16_t>(ToUint(text, rest.substr(0, c2), "local port", 1, 65535));
      spec.remote_port = static_cast<std::uint16_t>(ToUint(text, rest.substr(c2 + 1), "remote port", 1, 65535));
      if (spec.local_port == spec.remote_port) Fail(text, "local and remote port are the same");
    }
    return spec;
  }
  if (text.starts_with(kSerial)) {
    spec.kind = LinkKind::kSerial;
    std::string_view rest = text.substr(kSerial.size());
    const auto at = rest.rfind('@');
    spec.device = std::string(rest.substr(0, at));
    if (at != std::string_view::npos) {
      spec.baud = ToUint(text, rest.substr(at + 1), "baud", 1, 4000000);
      if (std::find(kBauds.begin(), kBauds.end(), spec.baud) == kBauds.end()) {
        Fail(text, fmt::format("baud {} is not a standard rate (9600 .. 3000000, e.g. 115200, 921600)",
                               spec.baud));
      }
    }
    if (spec.device.empty() || spec.device[0] != '/') {
      Fail(text, "expected serial:/dev/DEVICE@BAUD with an absolute device path");
    }
    return spec;
  }
  if (text == kPty) {
    spec.kind = LinkKind::kPtyCreate;
    return spec;
  }
  if (text.starts_with("pty:")) {
    spec.kind = LinkKind::kPtyOpen;
    spec.device = std::string(text.substr(4));
    if (spec.device.empty() || spec.device[0] != '/') Fail(text, "expected pty:/dev/pts/N");
    return spec;
  }
  Fail(text, "unknown link; expected udp://HOST:LOCALPORT:REMOTEPORT, udp://HOST:PORT, "
             "serial:/dev/ttyX@BAUD, pty or pty:/dev/pts/N");
}

std::unique_ptr<Transport> OpenTransport(const LinkSpec& spec, std::string* pty_slave_path,
                                         std::size_t queue_capacity) {
  try {
    switch (spec.kind) {
      case LinkKind::kUdp: {
        UdpConfig c;
        c.local_host = spec.host;
        c.remote_host = spec.host;
        c.local_port = spec.local_port;
        c.remote_port = spec.remote_port;
        return std::make_unique<UdpTransport>(c);
      }
      case LinkKind::kSerial:
        return OpenSerial(spec.device, spec.baud, queue_capacity);
      case LinkKind::kPtyOpen:
        return OpenSerial(spec.device, spec.baud, queue_capacity);
      case LinkKind::kPtyCreate: {
        PtyMaster m = CreatePtyPair(queue_capacity);
        if (pty_slave_path != nullptr) *pty_slave_path = m.slave_path;
        return std::move(m.transport);
      }
    }
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("--link '{}': {}", spec.text, e.what()));
  }
  throw ConfigError(fmt::format("--link '{}': unsupported", spec.text));
}

}  // namespace fsvf::link
