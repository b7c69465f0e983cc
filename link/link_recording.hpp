#pragma once
// Raw link recordings (`--record-link FILE`) and their replay (`flight_sw --replay FILE`).
//
// File format (little-endian), version 1:
//   header  8 bytes  magic "FSVFLNK1"
//           4 bytes  uint32 format version (1)
//           4 bytes  uint32 role of the recording process (1 vehicle_sim, 2 flight_sw)
//   chunks  8 bytes  int64 t_ns: CLOCK_MONOTONIC when the bytes were read, minus the recording start
//           4 bytes  uint32 n: byte count (1 .. 65536)
//           n bytes  the bytes exactly as the transport delivered them (one UDP datagram, or one
//                    read() of a serial/pty stream), garbage and handshakes included
// A file cut short inside a chunk (a killed process) is read up to its last whole chunk.
// The writer buffers in stdio (1 MiB) and is flushed at Close: appending costs a memcpy on the
// G&C thread, the write() happens once a MiB.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/msg/messages.hpp"
#include "common/time/time.hpp"
#include "link/transport.hpp"

namespace fsvf::link {

inline constexpr char kRecordingMagic[8] = {'F', 'S', 'V', 'F', 'L', 'N', 'K', '1'};
inline constexpr std::uint32_t kRecordingVersion = 1;

struct RecordedChunk {
  TimeNs t_ns = 0;
  std::vector<std::uint8_t> bytes;
};

struct Recording {
  std::uint32_t role = 0;  ///< 1 vehicle_sim, 2 flight_sw
  std::vector<RecordedChunk> chunks;
  bool truncated = false;  ///< the file ended inside a chunk (the rest is dropped)
};

class LinkRecordWriter {
 public:
  /// Creates FILE and writes the header. Throws ConfigError ("--record-link 'FILE': reason").
  LinkRecordWriter(const std::string& path, std::uint32_t role);
  ~LinkRecordWriter();
  LinkRecordWriter(const LinkRecordWriter&) = delete;
  LinkRecordWriter& operator=(const LinkRecordWriter&) = delete;

  /// Appends one chunk (t from MonotonicNowNs). Never throws; an I/O error is counted.
  void Append(TimeNs now_ns, std::span<const std::uint8_t> bytes);
  /// Flushes and closes; returns false if any write failed (then Errors() > 0).
  bool Close();
  [[nodiscard]] std::uint64_t Chunks() const { return chunks_; }
  [[nodiscard]] std::uint64_t Bytes() const { return bytes_; }
  [[nodiscard]] std::uint64_t Errors() const { return errors_; }

 private:
  std::FILE* f_ = nullptr;
  std::vector<char> buffer_;
  TimeNs t0_ns_ = 0;
  std::uint64_t chunks_ = 0;
  std::uint64_t bytes_ = 0;
  std::uint64_t errors_ = 0;
};

/// Reads a recording. Throws ConfigError naming the file (missing, not a recording, other version).
[[nodiscard]] Recording ReadRecording(const std::string& path);

/// The first valid Handshake in the recording (the peer's), decoded as the endpoint would; nullopt if
/// there is none. A replay agrees with the recorded peer's run mode through it.
[[nodiscard]] std::optional<msg::Handshake> FirstHandshake(const Recording& recording);

/// The recorded bytes as a transport: each Read returns the next chunk at once (time is not
/// replayed: the replay runs in lockstep), then kPeerClosed at the end. Writes are discarded and
/// counted (the replaying process answers into nothing).
class ReplayTransport final : public Transport {
 public:
  explicit ReplayTransport(Recording recording, std::string description);
  WriteStatus Write(std::span<const std::uint8_t> frame) override;
  ReadResult Read(std::span<std::uint8_t> buf, TimeNs timeout_ns) override;
  [[nodiscard]] std::string Describe() const override { return description_; }
  [[nodiscard]] bool AtEnd() const { return next_ >= recording_.chunks.size(); }

 private:
  Recording recording_;
  std::string description_;
  std::size_t next_ = 0;
  std::size_t offset_ = 0;  // into chunk next_ when buf is smaller than the chunk
};

}  // namespace fsvf::link
