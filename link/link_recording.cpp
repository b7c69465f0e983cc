#include "link/link_recording.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include <fmt/format.h>

#include "common/config/config_node.hpp"
#include "link/frame_codec.hpp"
#include "link/message_codec.hpp"

namespace fsvf::link {
namespace {

template <class T>
void PutLe(std::vector<std::uint8_t>& out, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) out.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i)));
}
template <class T>
T GetLe(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return static_cast<T>(v);
}
constexpr std::size_t kMaxChunk = 65536;

}  // namespace

LinkRecordWriter::LinkRecordWriter(const std::string& path, std::uint32_t role) : buffer_(1u << 20) {
  f_ = std::fopen(path.c_str(), "wb");
  if (f_ == nullptr) {
    throw ConfigError(fmt::format("--record-link '{}': cannot create: {}", path, std::strerror(errno)));
  }
  std::setvbuf(f_, buffer_.data(), _IOFBF, buffer_.size());
  std::vector<std::uint8_t> h(std::begin(kRecordingMagic), std::end(kRecordingMagic));
  PutLe<std::uint32_t>(h, kRecordingVersion);
  PutLe<std::uint32_t>(h, role);
  if (std::fwrite(h.data(), 1, h.size(), f_) != h.size()) ++errors_;
  t0_ns_ = -1;
}

LinkRecordWriter::~LinkRecordWriter() { (void)Close(); }

void LinkRecordWriter::Append(TimeNs now_ns, std::span<const std::uint8_t> bytes) {
  if (f_ == nullptr || bytes.empty()) return;
  if (t0_ns_ < 0) t0_ns_ = now_ns;
  std::uint8_t head[12];
  const auto t = static_cast<std::uint64_t>(now_ns - t0_ns_);
  const auto n = static_cast<std::uint32_t>(std::min(bytes.size(), kMaxChunk));
  for (int i = 0; i < 8; ++i) head[i] = static_cast<std::uint8_t>(t >> (8 * i));
  for (int i = 0; i < 4; ++i) head[8 + i] = static_cast<std::uint8_t>(n >> (8 * i));
  if (std::fwrite(head, 1, sizeof head, f_) != sizeof head || std::fwrite(bytes.data(), 1, n, f_) != n) {
    ++errors_;
    return;
  }
  ++chunks_;
  bytes_ += n;
}

bool LinkRecordWriter::Close() {
  if (f_ == nullptr) return errors_ == 0;
  if (std::fflush(f_) != 0) ++errors_;
  if (std::fclose(f_) != 0) ++errors_;
  f_ = nullptr;
  return errors_ == 0;
}

Recording ReadRecording(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("--replay '{}': cannot open: {}", path, std::strerror(errno)));
  const std::vector<std::uint8_t> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < 16 || !std::equal(std::begin(kRecordingMagic), std::end(kRecordingMagic), data.begin(),
                                      [](char a, std::uint8_t b) { return static_cast<std::uint8_t>(a) == b; })) {
    throw ConfigError(fmt::format("--replay '{}': not a link recording (no FSVFLNK1 header)", path));
  }
  const auto version = GetLe<std::uint32_t>(data.data() + 8);
  if (version != kRecordingVersion) {
    throw ConfigError(fmt::format("--replay '{}': recording format version {} (this build reads {})", path,
                                  version, kRecordingVersion));
  }
  Recording r;
  r.role = GetLe<std::uint32_t>(data.data() + 12);
  std::size_t p = 16;
  while (p < data.size()) {
    if (data.size() - p < 12) {
      r.truncated = true;
      break;
    }
    const auto t = GetLe<std::int64_t>(data.data() + p);
    const auto n = GetLe<std::uint32_t>(data.data() + p + 8);
    if (n == 0 || n > kMaxChunk) {
      throw ConfigError(fmt::format("--replay '{}': byte {}: chunk length {} (1..{})", path, p + 8, n, kMaxChunk));
    }
    if (data.size() - p - 12 < n) {
      r.truncated = true;
      break;
    }
    RecordedChunk c;
    c.t_ns = t;
    c.bytes.assign(data.begin() + static_cast<std::ptrdiff_t>(p + 12),
                   data.begin() + static_cast<std::ptrdiff_t>(p + 12 + n));
    r.chunks.push_back(std::move(c));
    p += 12 + n;
  }
  return r;
}

std::optional<msg::Handshake> FirstHandshake(const Recording& recording) {
  auto decoder = std::make_unique<FrameDecoder>(MessageIdTable());
  for (const RecordedChunk& c : recording.chunks) {
    std::size_t pos = 0;
    while (pos < c.bytes.size()) {
      pos += decoder->Feed({c.bytes.data() + pos, c.bytes.size() - pos});
      Frame f;
      DecodeStatus ds = DecodeStatus::kNeedMore;
      while ((ds = decoder->Next(f)) != DecodeStatus::kNeedMore) {
        AnyMessage m;
        if (ds == DecodeStatus::kFrame && DecodeMessage(f, m) == MessageStatus::kOk) {
          if (const auto* h = std::get_if<msg::Handshake>(&m)) return *h;
        }
      }
    }
  }
  return std::nullopt;
}

ReplayTransport::ReplayTransport(Recording recording, std::string description)
    : recording_(std::move(recording)), description_(std::move(description)) {}

WriteStatus ReplayTransport::Write(std::span<const std::uint8_t> frame) {
  ++stats_.writes;
  stats_.bytes_out += frame.size();
  return WriteStatus::kSent;
}

ReadResult ReplayTransport::Read(std::span<std::uint8_t> buf, TimeNs /*timeout_ns*/) {
  if (AtEnd()) return {IoStatus::kPeerClosed, 0, 0};
  const std::vector<std::uint8_t>& c = recording_.chunks[next_].bytes;
  const std::size_t n = std::min(buf.size(), c.size() - offset_);
  std::memcpy(buf.data(), c.data() + offset_, n);
  offset_ += n;
  if (offset_ >= c.size()) {
    ++next_;
    offset_ = 0;
  }
  stats_.bytes_in += n;
  return {IoStatus::kOk, n, 0};
}

}  // namespace fsvf::link
