#include "link/transport.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>

// GCC 12 reports a false "potential null pointer dereference" inside Asio's scheduler once inlined.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>
#include <boost/asio/serial_port.hpp>
#pragma GCC diagnostic pop
#include <fmt/format.h>

#include "common/config/config_node.hpp"
#include "common/time/monotonic_clock.hpp"

namespace fsvf::link {
namespace asio = boost::asio;

namespace {

// Waits for POLLIN on fd up to timeout_ns. Returns poll's revents (0 on timeout), or -1 on error.
int WaitReadable(int fd, TimeNs timeout_ns) {
  pollfd p{fd, POLLIN, 0};
  const TimeNs t = std::max<TimeNs>(timeout_ns, 0);
  timespec ts{static_cast<time_t>(t / kNsPerSecond), static_cast<long>(t % kNsPerSecond)};
  for (;;) {
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r >= 0) return r == 0 ? 0 : p.revents;
    if (errno != EINTR) return -1;
  }
}

void SetNonBlocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL, 0);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// StreamTransport

StreamTransport::StreamTransport(int fd, std::string description, std::size_t queue_capacity)
    // At least one whole frame must fit, else the tail of a partly written frame could be dropped.
    : fd_(fd), description_(std::move(description)), queue_(std::max<std::size_t>(queue_capacity, 512)) {
  SetNonBlocking(fd_);
}

StreamTransport::~StreamTransport() {
  if (fd_ >= 0) ::close(fd_);
}

void StreamTransport::Flush() {
  while (queue_len_ > 0) {
    const ssize_t n = ::write(fd_, queue_.data() + queue_head_, queue_len_);
    if (n > 0) {
      const auto u = static_cast<std::size_t>(n);
      stats_.bytes_out += u;
      queue_head_ += u;
      queue_len_ -= u;
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      // Peer gone (EIO) or device error: what is queued cannot be delivered any more.
      ++stats_.write_errors;
      stats_.bytes_dropped += queue_len_;
      queue_len_ = 0;
      failed_ = true;
    }
    break;
  }
  if (queue_len_ == 0) queue_head_ = 0;
}

WriteStatus StreamTransport::Write(std::span<const std::uint8_t> frame) {
  ++stats_.writes;
  Flush();
  std::size_t done = 0;
  if (queue_len_ == 0) {
    while (done < frame.size()) {
      const ssize_t n = ::write(fd_, frame.data() + done, frame.size() - done);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
        stats_.bytes_out += done;
        ++stats_.write_errors;
        ++stats_.frames_dropped;
        stats_.bytes_dropped += frame.size() - done;
        failed_ = true;
        return WriteStatus::kError;
      }
      break;
    }
    stats_.bytes_out += done;
    if (done == frame.size()) return WriteStatus::kSent;
  }
  const std::size_t rest = frame.size() - done;
  if (queue_len_ + rest > queue_.size()) {
    // Only reachable with done == 0 (a partial write leaves an empty queue), so no torn frame.
    ++stats_.frames_dropped;
    stats_.bytes_dropped += rest;
    return WriteStatus::kDropped;
  }
  if (queue_head_ + queue_len_ + rest > queue_.size()) {
    std::memmove(queue_.data(), queue_.data() + queue_head_, queue_len_);
    queue_head_ = 0;
  }
  std::memcpy(queue_.data() + queue_head_ + queue_len_, frame.data() + done, rest);
  queue_len_ += rest;
  stats_.max_queued_bytes = std::max(stats_.max_queued_bytes, queue_len_);
  return WriteStatus::kQueued;
}

ReadResult StreamTransport::Read(std::span<std::uint8_t> buf, TimeNs timeout_ns) {
  Flush();
  const TimeNs deadline = MonotonicNowNs() + timeout_ns;
  for (;;) {
    const ssize_t n = ::read(fd_, buf.data(), buf.size());
    if (n > 0) {
      stats_.bytes_in += static_cast<std::size_t>(n);
      return {IoStatus::kOk, static_cast<std::size_t>(n), 0};
    }
    if (n == 0) return {IoStatus::kPeerClosed, 0, 0};  // pty slave: the master closed
    if (errno == EINTR) continue;
    if (errno == EIO) return {IoStatus::kPeerClosed, 0, EIO};  // pty master: the slave closed
    if (errno != EAGAIN && errno != EWOULDBLOCK) {
      ++stats_.read_errors;
      return {IoStatus::kError, 0, errno};
    }
    const TimeNs left = deadline - MonotonicNowNs();
    if (left <= 0) return {IoStatus::kTimeout, 0, 0};
    const int rev = WaitReadable(fd_, left);
    if (rev < 0) {
      ++stats_.read_errors;
      return {IoStatus::kError, 0, errno};
    }
    if (rev == 0) return {IoStatus::kTimeout, 0, 0};
    // Readable or hung up: the next read() says which.
  }
}

// ---------------------------------------------------------------------------------------------
// UdpTransport

struct UdpTransport::Impl {
  asio::io_context io;
  asio::ip::udp::socket socket{io};
  asio::ip::udp::endpoint remote;
  std::string description;
};

namespace {
asio::ip::address_v4 ParseHost(const std::string& host, const char* what) {
  const std::string h = host == "localhost" ? "127.0.0.1" : host;
  boost::system::error_code ec;
  const auto a = asio::ip::make_address_v4(h, ec);
  if (ec) throw ConfigError(fmt::format("udp: {} host '{}' is not an IPv4 address", what, host));
  return a;
}
}  // namespace

UdpTransport::UdpTransport(const UdpConfig& config) : impl_(std::make_unique<Impl>()) {
  const asio::ip::udp::endpoint local(ParseHost(config.local_host, "local"), config.local_port);
  impl_->remote = asio::ip::udp::endpoint(ParseHost(config.remote_host, "remote"), config.remote_port);
  boost::system::error_code ec;
  impl_->socket.open(asio::ip::udp::v4(), ec);
  if (!ec) impl_->socket.bind(local, ec);
  if (ec) {
    throw ConfigError(fmt::format("udp: cannot bind {}:{}: {}", config.local_host, config.local_port,
                                  ec.message()));
  }
  impl_->socket.set_option(asio::socket_base::receive_buffer_size(config.socket_buffer_bytes), ec);
  impl_->socket.set_option(asio::socket_base::send_buffer_size(config.socket_buffer_bytes), ec);
  impl_->socket.non_blocking(true, ec);
  impl_->description = fmt::format("udp {}:{} -> {}:{}", config.local_host, LocalPort(),
                                   config.remote_host, config.remote_port);
}

UdpTransport::~UdpTransport() = default;

std::string UdpTransport::Describe() const { return impl_->description; }

std::uint16_t UdpTransport::LocalPort() const {
  boost::system::error_code ec;
  return impl_->socket.local_endpoint(ec).port();
}

void UdpTransport::SetRemotePort(std::uint16_t port) { impl_->remote.port(port); }

WriteStatus UdpTransport::Write(std::span<const std::uint8_t> frame) {
  ++stats_.writes;
  boost::system::error_code ec;
  const std::size_t n = impl_->socket.send_to(asio::buffer(frame.data(), frame.size()), impl_->remote, 0, ec);
  if (!ec && n == frame.size()) {
    stats_.bytes_out += n;
    return WriteStatus::kSent;
  }
  ++stats_.frames_dropped;
  stats_.bytes_dropped += frame.size();
  if (ec == asio::error::would_block || ec == asio::error::no_buffer_space) return WriteStatus::kDropped;
  ++stats_.write_errors;  // e.g. ECONNREFUSED reported for an earlier datagram: the peer is not there
  return WriteStatus::kError;
}

ReadResult UdpTransport::Read(std::span<std::uint8_t> buf, TimeNs timeout_ns) {
  const TimeNs deadline = MonotonicNowNs() + timeout_ns;
  const int fd = impl_->socket.native_handle();
  for (;;) {
    asio::ip::udp::endpoint from;
    boost::system::error_code ec;
    const std::size_t n = impl_->socket.receive_from(asio::buffer(buf.data(), buf.size()), from, 0, ec);
    if (!ec) {
      if (from != impl_->remote) {
        ++stats_.foreign_datagrams;  // not our peer: never fed to the decoder
        continue;
      }
      stats_.bytes_in += n;
      return {IoStatus::kOk, n, 0};
    }
    if (ec != asio::error::would_block && ec != asio::error::try_again &&
        ec != asio::error::connection_refused) {
      ++stats_.read_errors;
      return {IoStatus::kError, 0, ec.value()};
    }
    const TimeNs left = deadline - MonotonicNowNs();
    if (left <= 0) return {IoStatus::kTimeout, 0, 0};
    const int rev = WaitReadable(fd, left);
    if (rev < 0) {
      ++stats_.read_errors;
      return {IoStatus::kError, 0, errno};
    }
    if (rev == 0) return {IoStatus::kTimeout, 0, 0};
  }
}

// ---------------------------------------------------------------------------------------------
// Serial ports and pseudo-terminals

std::unique_ptr<StreamTransport> OpenSerial(const std::string& device, std::uint32_t baud,
                                            std::size_t queue_capacity) {
  asio::io_context io;
  asio::serial_port port(io);
  boost::system::error_code ec;
  port.open(device, ec);  // Asio puts the line in raw mode (no echo, no canonical input, CS8, CREAD)
  if (ec) throw ConfigError(fmt::format("serial: cannot open '{}': {}", device, ec.message()));
  using Base = asio::serial_port_base;
  port.set_option(Base::baud_rate(baud), ec);
  if (ec) throw ConfigError(fmt::format("serial: '{}': cannot set {} baud: {}", device, baud, ec.message()));
  port.set_option(Base::character_size(8), ec);
  if (!ec) port.set_option(Base::parity(Base::parity::none), ec);
  if (!ec) port.set_option(Base::stop_bits(Base::stop_bits::one), ec);
  if (!ec) port.set_option(Base::flow_control(Base::flow_control::none), ec);
  if (ec) throw ConfigError(fmt::format("serial: '{}': cannot set 8N1 without flow control: {}", device, ec.message()));
  // The descriptor outlives the Asio object (termios settings belong to the device).
  const int fd = ::dup(port.native_handle());
  if (fd < 0) throw ConfigError(fmt::format("serial: '{}': dup failed: {}", device, std::strerror(errno)));
  return std::make_unique<StreamTransport>(fd, fmt::format("serial {}@{}", device, baud), queue_capacity);
}

PtyMaster CreatePtyPair(std::size_t queue_capacity) {
  const int m = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (m < 0) throw ConfigError(fmt::format("pty: posix_openpt failed: {}", std::strerror(errno)));
  char name[128] = {};
  termios tio{};
  if (::grantpt(m) != 0 || ::unlockpt(m) != 0 || ::ptsname_r(m, name, sizeof name) != 0 ||
      ::tcgetattr(m, &tio) != 0) {
    const int e = errno;
    ::close(m);
    throw ConfigError(fmt::format("pty: cannot set up the pair: {}", std::strerror(e)));
  }
  // Raw at once: the default line discipline echoes and translates bytes written before the peer opens.
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  if (::tcsetattr(m, TCSANOW, &tio) != 0) {
    const int e = errno;
    ::close(m);
    throw ConfigError(fmt::format("pty: cannot set raw mode: {}", std::strerror(e)));
  }
  PtyMaster out;
  out.slave_path = name;
  out.transport = std::make_unique<StreamTransport>(m, fmt::format("pty master (peer {})", name), queue_capacity);
  return out;
}

}  // namespace fsvf::link
