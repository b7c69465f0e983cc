#pragma once
// Byte transports for the link: UDP datagrams, serial ports and pseudo-terminals.
//
// Contract for the periodic task: Write never blocks (non-blocking fds; a frame that does not fit the
// bounded outbound queue is dropped whole and counted, never sent in part), Read waits at most its
// timeout. Sockets and serial ports are opened and configured through Boost.Asio (endpoint parsing,
// termios 8N1/raw/baud); the I/O itself is non-blocking read/write/poll on the native descriptor,
// because Asio's synchronous calls have no timeout and its asynchronous ones need an io_context loop
// and per-operation handlers in the G&C thread, which buys nothing for one descriptor polled per tick.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/time/time.hpp"

namespace fsvf::link {

enum class IoStatus : std::uint8_t {
  kOk,          ///< bytes were read
  kTimeout,     ///< nothing within the timeout
  kPeerClosed,  ///< the other end went away (pty EIO/EOF, serial device gone)
  kError,       ///< unexpected OS error (errno in ReadResult::error)
};

struct ReadResult {
  IoStatus status = IoStatus::kTimeout;
  std::size_t bytes = 0;
  int error = 0;
};

enum class WriteStatus : std::uint8_t {
  kSent,     ///< handed to the OS completely
  kQueued,   ///< (partly) waiting in the outbound queue, flushed by later Write/Read/Flush calls
  kDropped,  ///< the queue (or the socket buffer) is full: frame dropped and counted
  kError,    ///< OS error (counted); the frame is lost
};

struct TransportStats {
  std::uint64_t bytes_out = 0;        ///< bytes handed to the OS
  std::uint64_t bytes_in = 0;
  std::uint64_t writes = 0;           ///< Write calls
  std::uint64_t frames_dropped = 0;   ///< Write calls dropped whole
  std::uint64_t bytes_dropped = 0;
  std::uint64_t write_errors = 0;
  std::uint64_t read_errors = 0;
  std::uint64_t foreign_datagrams = 0;  ///< UDP datagrams from another address than the peer (ignored)
  std::size_t max_queued_bytes = 0;     ///< high-water mark of the outbound queue
};

class Transport {
 public:
  virtual ~Transport() = default;
  Transport() = default;
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  /// Sends one frame (all of it, or nothing). Never blocks.
  virtual WriteStatus Write(std::span<const std::uint8_t> frame) = 0;
  /// Flushes queued output, then waits up to `timeout_ns` (0: just look) for input.
  virtual ReadResult Read(std::span<std::uint8_t> buf, TimeNs timeout_ns) = 0;
  /// Pushes queued output as far as the OS takes it, without waiting.
  virtual void Flush() {}
  [[nodiscard]] virtual std::size_t Queued() const { return 0; }
  [[nodiscard]] virtual std::string Describe() const = 0;
  [[nodiscard]] const TransportStats& Stats() const { return stats_; }

 protected:
  TransportStats stats_;
};

/// Byte stream on a file descriptor (serial port, either side of a pty), with a bounded queue.
class StreamTransport final : public Transport {
 public:
  /// Takes ownership of `fd` (made non-blocking here). The queue holds at least 512 bytes.
  StreamTransport(int fd, std::string description, std::size_t queue_capacity = 4096);
  ~StreamTransport() override;

  WriteStatus Write(std::span<const std::uint8_t> frame) override;
  ReadResult Read(std::span<std::uint8_t> buf, TimeNs timeout_ns) override;
  void Flush() override;
  [[nodiscard]] std::size_t Queued() const override { return queue_len_; }
  [[nodiscard]] std::string Describe() const override { return description_; }
  [[nodiscard]] int Fd() const { return fd_; }

 private:
  int fd_;
  std::string description_;
  std::vector<std::uint8_t> queue_;  // sized once; [queue_head_, queue_head_ + queue_len_) pending
  std::size_t queue_head_ = 0;
  std::size_t queue_len_ = 0;
  bool failed_ = false;
};

struct UdpConfig {
  std::string local_host = "127.0.0.1";
  std::uint16_t local_port = 0;  ///< 0: any free port (tests read it back with LocalPort)
  std::string remote_host = "127.0.0.1";
  std::uint16_t remote_port = 0;
  int socket_buffer_bytes = 256 * 1024;
};

/// One datagram per frame, bound to local, sending to and accepting only from remote.
class UdpTransport final : public Transport {
 public:
  explicit UdpTransport(const UdpConfig& config);  ///< throws ConfigError on a bad address or port
  ~UdpTransport() override;

  WriteStatus Write(std::span<const std::uint8_t> frame) override;
  ReadResult Read(std::span<std::uint8_t> buf, TimeNs timeout_ns) override;
  [[nodiscard]] std::string Describe() const override;
  [[nodiscard]] std::uint16_t LocalPort() const;
  void SetRemotePort(std::uint16_t port);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Opens and configures a serial device (or a pty slave) through Asio: baud, 8N1, no flow control,
/// raw mode. Throws ConfigError naming the device on failure.
std::unique_ptr<StreamTransport> OpenSerial(const std::string& device, std::uint32_t baud,
                                            std::size_t queue_capacity = 4096);

/// A new pseudo-terminal pair in raw mode; this process keeps the master, the peer opens slave_path.
struct PtyMaster {
  std::unique_ptr<StreamTransport> transport;
  std::string slave_path;
};
PtyMaster CreatePtyPair(std::size_t queue_capacity = 4096);  ///< throws ConfigError on failure

}  // namespace fsvf::link
