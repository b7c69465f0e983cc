// udp_spoof: sends garbage UDP datagrams to 127.0.0.1:TO that carry the source port FROM (the SVF
// peer's), through a raw socket (needs CAP_NET_RAW; exits 3 when not permitted, saying so, and the
// test is then skipped), the way a misbehaving bench device on the peer's address would.
//   udp_spoof --to PORT --from PORT --rate HZ [--burst N] [--seconds S] [--seed N]
// Each tick sends `burst` datagrams of 1..300 random bytes; one in four starts with the frame sync
// 0xA5 0x5A and a plausible header (version 1, a known id, its length), so the decoder must resync
// behind fake frames. Prints the number of datagrams and bytes sent as JSON. Exit codes (the one
// table, docs/exit_codes.md): 0 done, 2 usage, 3 no raw socket here (or a send that fails).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace {

int Usage(const char* why) {
  std::fprintf(stderr, "udp_spoof: %s\nusage: udp_spoof --to PORT --from PORT --rate HZ [--burst N] "
                       "[--seconds S] [--seed N]\n", why);
  return 2;
}

bool ParseLong(const char* s, long lo, long hi, long& out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  long to = 0, from = 0, rate = 0, burst = 1, seconds = 10, seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("udp_spoof: garbage UDP datagrams carrying the SVF peer's source port (raw socket, tests)\n"
                  "usage: udp_spoof --to PORT --from PORT --rate HZ [--burst N (1)] [--seconds S (10)] "
                  "[--seed N (1)]\nexit 0 done, 2 usage, 3 no raw socket here\n");
      return 0;
    }
    if (a == "--version") {
      std::printf("udp_spoof %s (%s)\n", FSVF_VERSION, FSVF_GIT_REVISION);
      return 0;
    }
    if (i + 1 >= argc) return Usage(("option " + a + " needs a value").c_str());
    long* dst = a == "--to" ? &to : a == "--from" ? &from : a == "--rate" ? &rate : a == "--burst" ? &burst
              : a == "--seconds" ? &seconds : a == "--seed" ? &seed : nullptr;
    if (dst == nullptr) return Usage(("unknown option " + a).c_str());
    if (!ParseLong(argv[++i], 1, 1000000, *dst)) return Usage(("option " + a + ": not an integer in 1..1e6").c_str());
  }
  if (to == 0 || from == 0 || rate == 0) return Usage("--to, --from and --rate are required");
  if (to > 65535 || from > 65535) return Usage("ports are 1..65535");
  const int fd = ::socket(AF_INET, SOCK_RAW, IPPROTO_UDP);  // we write the UDP header, the kernel the IP one
  if (fd < 0) {
    std::fprintf(stderr, "udp_spoof: no raw socket here (CAP_NET_RAW): %s\n", std::strerror(errno));
    return 3;
  }
  sockaddr_in dst{};
  dst.sin_family = AF_INET;
  dst.sin_port = htons(static_cast<std::uint16_t>(to));
  dst.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
  std::vector<std::uint8_t> pkt(8 + 300);
  std::uint64_t sent = 0, bytes = 0, errors = 0;
  const long ticks = rate * seconds;
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  const long period_ns = 1000000000L / rate;
  for (long t = 0; t < ticks; ++t) {
    for (long b = 0; b < burst; ++b) {
      const std::size_t n = 1 + rng() % 300;
      std::uint8_t* p = pkt.data() + 8;
      for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(rng());
      if (rng() % 4 == 0 && n >= 8) {  // a fake frame header: sync, version 1, id 1 or 2, its length
        p[0] = 0xA5; p[1] = 0x5A; p[2] = 1; p[3] = static_cast<std::uint8_t>(1 + rng() % 2);
        p[6] = 160; p[7] = 0;
      }
      const std::uint16_t len = static_cast<std::uint16_t>(8 + n);
      const std::uint16_t h[4] = {htons(static_cast<std::uint16_t>(from)), htons(static_cast<std::uint16_t>(to)),
                                  htons(len), 0};  // checksum 0: none (IPv4)
      std::memcpy(pkt.data(), h, 8);
      if (::sendto(fd, pkt.data(), len, 0, reinterpret_cast<const sockaddr*>(&dst), sizeof dst) == len) {
        ++sent;
        bytes += n;
      } else {
        ++errors;
      }
    }
    next.tv_nsec += period_ns;
    while (next.tv_nsec >= 1000000000L) { next.tv_nsec -= 1000000000L; ++next.tv_sec; }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  }
  std::printf("{\"datagrams\": %llu, \"bytes\": %llu, \"errors\": %llu}\n", static_cast<unsigned long long>(sent),
              static_cast<unsigned long long>(bytes), static_cast<unsigned long long>(errors));
  ::close(fd);
  return 0;
}
