#pragma once
// Link specification strings (command line --link):
//   udp://HOST:LOCALPORT:REMOTEPORT   bind HOST:LOCALPORT, talk to HOST:REMOTEPORT
//   udp://HOST:PORT                   role-derived pair: vehicle_sim binds PORT and talks to PORT+1,
//                                     flight_sw binds PORT+1 and talks to PORT
//   serial:/dev/ttyX@BAUD             serial device, 8N1, no flow control, raw (BAUD default 115200)
//   pty                               create a pseudo-tty pair, keep the master; the slave path is
//                                     reported (LinkEndpoint::PtySlavePath) for the peer
//   pty:/dev/pts/N                    open the slave of a pair created by the peer or the launcher
// HOST is an IPv4 literal or "localhost" (no name resolution). Errors: fsvf::ConfigError
// "--link 'TEXT': reason".
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "link/handshake.hpp"
#include "link/transport.hpp"

namespace fsvf::link {

enum class LinkKind : std::uint8_t { kUdp, kSerial, kPtyCreate, kPtyOpen };

struct LinkSpec {
  LinkKind kind = LinkKind::kUdp;
  std::string text;                  ///< as given
  std::string host = "127.0.0.1";    ///< UDP
  std::uint16_t local_port = 0;
  std::uint16_t remote_port = 0;
  std::string device;                ///< serial device or pty slave path
  std::uint32_t baud = 115200;
};

[[nodiscard]] LinkSpec ParseLinkSpec(std::string_view text, Role role);

/// Opens the transport; for kPtyCreate, `pty_slave_path` receives the slave's path.
[[nodiscard]] std::unique_ptr<Transport> OpenTransport(const LinkSpec& spec, std::string* pty_slave_path,
                                                       std::size_t queue_capacity = 4096);

}  // namespace fsvf::link
