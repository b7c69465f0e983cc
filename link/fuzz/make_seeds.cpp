// Writes a small seed corpus for link_fuzz: one valid frame of every message in both modes.
#include <cstdio>
#include <string>

#include "link/message_codec.hpp"

using namespace fsvf;
using namespace fsvf::link;

namespace {
void Write(const std::string& path, const std::uint8_t* data, std::size_t n) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return;
  std::fwrite(data, 1, n, f);
  std::fclose(f);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const AnyMessage messages[] = {msg::SensorFrame{}, msg::ActuatorCommand{}, msg::Handshake{}};
  int k = 0;
  for (const AnyMessage& m : messages) {
    std::uint8_t buf[kMaxFrameSize + 1];
    buf[0] = 1;  // raw mode, 1-byte chunks
    const std::size_t n = EncodeAny(m, 7, {buf + 1, kMaxFrameSize});
    Write(dir + "/raw_" + std::to_string(k), buf, n + 1);
    // CRC-fixed mode: [0][id][len lo][len hi][payload]
    std::uint8_t fixed[kMaxFrameSize + 4];
    fixed[0] = 0;
    fixed[1] = buf[1 + 3];
    fixed[2] = buf[1 + 6];
    fixed[3] = buf[1 + 7];
    const std::size_t len = n - kFrameOverhead;
    for (std::size_t i = 0; i < len; ++i) fixed[4 + i] = buf[1 + kHeaderSize + i];
    Write(dir + "/fixed_" + std::to_string(k), fixed, len + 4);
    ++k;
  }
  return 0;
}
