// link_mitm: a man in the middle of the SVF's UDP link, for the svf link-attack tests. It forwards
// every datagram between vehicle_sim and flight_sw and, as told, replays, reorders, forges and
// holds frames the way a misbehaving bench device or a hostile peer on the link would. It owns the
// sequence numbers of each direction it forwards (every frame is re-sent with its own count), so an
// injected frame looks like the peer's next one: the receiver cannot drop it by its number alone.
//
//   link_mitm --port P [attacks] [--seed N] [--stats FILE]
//     vehicle_sim: --link udp://127.0.0.1:P:P+1       flight_sw: --link udp://127.0.0.1:P+3:P+2
//   attacks (any mix):
//     --replay-commands PROB      after a command, re-send the one of 2 commands earlier (20 ms at 100 Hz),
//     --replay-delay-ms MS        0..MS after it, uniformly (default 20: some land beside a newer command
//                                 in the receiver's drain, some alone)
//     --replay-frames PROB        the same for sensor frames towards flight_sw
//     --substitute-commands PROB  send the command of 2 commands earlier instead of the one received
//     --substitute-frames PROB    the same for sensor frames towards flight_sw
//     --swap PROB                 hold a datagram and send it after the next one (both directions)
//     --forge-jump-at S           at S s one sensor frame with its sequence number 30000 ahead
//     --old-frame-at S            at S s the sensor frame of 5 s before, its bytes as they were then
//     --stale-end-at S            at S s an end_of_run frame of another run (--stale-end-offset steps
//     --stale-end-offset N        from the current one: negative a shorter run, positive a longer one)
//     --future-frames-at S        from S s for 1 s, with every frame one of another run 300 steps ahead
//     --future-commands-at S      from S s for 1 s, with every command one for a frame 300 steps ahead
//     --after-end                 right behind each end_of_run frame, a copy of the frame before it
//     --hold-commands-ms MS       release the commands only every MS milliseconds
// Runs until SIGTERM or SIGINT; then writes its counters as JSON to --stats (or stdout).
// Exit codes: 0 done, 2 usage, 3 a socket it cannot open.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "common/time/monotonic_clock.hpp"
#include "link/frame_codec.hpp"
#include "link/message_codec.hpp"

namespace {

using namespace fsvf;
using namespace fsvf::link;

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int /*sig*/) { g_stop = 1; }

int Usage(const std::string& why) {
  std::fprintf(stderr, "link_mitm: %s\nusage: link_mitm --port P [--replay-commands PROB] [--swap PROB] "
                       "[--forge-jump-at S] [--old-frame-at S] [--stale-end-at S --stale-end-offset N] "
                       "[--future-frames-at S] [--after-end] [--hold-commands-ms MS] [--seed N] [--stats FILE]\n",
               why.c_str());
  return 2;
}

struct Options {
  int port = 0;
  double replay_commands = 0.0;
  double replay_frames = 0.0;
  double substitute_commands = 0.0;
  double substitute_frames = 0.0;
  long replay_delay_ms = 20;
  double swap = 0.0;
  std::optional<double> forge_jump_at, old_frame_at, stale_end_at, future_frames_at, future_commands_at;
  long stale_end_offset = -500;
  bool after_end = false;
  long hold_commands_ms = 0;
  long seed = 1;
  std::string stats;
};

struct Counters {
  std::uint64_t to_fsw = 0, to_sim = 0, replayed = 0, replayed_frames = 0, substituted = 0,
                substituted_frames = 0, swapped = 0, forged_jumps = 0, old_frames = 0,
                stale_ends = 0, future_frames = 0, future_commands = 0, after_end = 0, held_releases = 0;
};

int Bind(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return -1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// One direction: its socket, where it sends, and its own sequence count.
struct Direction {
  int fd = -1;
  sockaddr_in to{};
  std::uint16_t seq = 0;
  std::optional<std::vector<std::uint8_t>> held;  // --swap: waits for the next datagram

  void SendRaw(const std::vector<std::uint8_t>& bytes) const {
    (void)::sendto(fd, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  }
  /// Re-frames every frame of `bytes` with this direction's next sequence numbers.
  std::vector<std::uint8_t> Renumber(const std::vector<std::uint8_t>& bytes) {
    FrameDecoder dec(MessageIdTable());
    std::vector<std::uint8_t> out;
    std::size_t fed = 0;
    std::uint8_t buf[kMaxFrameSize];
    while (fed < bytes.size()) {
      fed += dec.Feed({bytes.data() + fed, bytes.size() - fed});
      Frame f;
      for (DecodeStatus st; (st = dec.Next(f)) != DecodeStatus::kNeedMore;) {
        if (st != DecodeStatus::kFrame) continue;
        const std::size_t n = EncodeFrame(f.id, seq++, f.payload, buf);
        out.insert(out.end(), buf, buf + n);
      }
    }
    return out;
  }
  template <class Msg>
  std::vector<std::uint8_t> Encode(const Msg& m) {
    std::uint8_t buf[kMaxFrameSize];
    const std::size_t n = EncodeMessage(m, seq++, buf);
    return {buf, buf + n};
  }
};

/// The first message of a datagram, if it decodes.
std::optional<AnyMessage> FirstMessage(const std::vector<std::uint8_t>& bytes) {
  FrameDecoder dec(MessageIdTable());
  dec.Feed(bytes);
  Frame f;
  for (DecodeStatus st; (st = dec.Next(f)) != DecodeStatus::kNeedMore;) {
    if (st != DecodeStatus::kFrame) continue;
    AnyMessage m;
    if (DecodeMessage(f, m) == MessageStatus::kOk) return m;
  }
  return std::nullopt;
}

bool ParseDouble(const char* s, double lo, double hi, double& out) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || !(v >= lo && v <= hi)) return false;
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("link_mitm: a man in the middle of the SVF's UDP link (tests)\n"
                  "usage: link_mitm --port P [--replay-commands PROB] [--replay-frames PROB] "
                  "[--substitute-commands PROB] [--substitute-frames PROB] [--replay-delay-ms MS (20)] [--swap PROB] "
                  "[--forge-jump-at S] [--old-frame-at S] [--stale-end-at S --stale-end-offset N (-500)] "
                  "[--future-frames-at S] [--future-commands-at S] [--after-end] [--hold-commands-ms MS] "
                  "[--seed N (1)] [--stats FILE]\nexit 0 done, 2 usage, 3 a port it cannot bind\n");
      return 0;
    }
    if (a == "--version") {
      std::printf("link_mitm %s (%s)\n", FSVF_VERSION, FSVF_GIT_REVISION);
      return 0;
    }
    if (a == "--after-end") {
      o.after_end = true;
      continue;
    }
    if (i + 1 >= argc) return Usage("option " + a + " needs a value");
    const char* v = argv[++i];
    double d = 0.0;
    const auto number = [&](double lo, double hi) {
      if (!ParseDouble(v, lo, hi, d)) {
        Usage("option " + a + ": '" + v + "' is not a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        std::exit(2);
      }
      return d;
    };
    if (a == "--port") o.port = static_cast<int>(number(1, 65532));
    else if (a == "--replay-commands") o.replay_commands = number(0, 1);
    else if (a == "--replay-frames") o.replay_frames = number(0, 1);
    else if (a == "--substitute-commands") o.substitute_commands = number(0, 1);
    else if (a == "--substitute-frames") o.substitute_frames = number(0, 1);
    else if (a == "--replay-delay-ms") o.replay_delay_ms = static_cast<long>(number(0, 1000));
    else if (a == "--swap") o.swap = number(0, 1);
    else if (a == "--forge-jump-at") o.forge_jump_at = number(0, 1e6);
    else if (a == "--old-frame-at") o.old_frame_at = number(5, 1e6);
    else if (a == "--stale-end-at") o.stale_end_at = number(0, 1e6);
    else if (a == "--stale-end-offset") o.stale_end_offset = static_cast<long>(number(-1e6, 1e6));
    else if (a == "--future-frames-at") o.future_frames_at = number(0, 1e6);
    else if (a == "--future-commands-at") o.future_commands_at = number(0, 1e6);
    else if (a == "--hold-commands-ms") o.hold_commands_ms = static_cast<long>(number(1, 10000));
    else if (a == "--seed") o.seed = static_cast<long>(number(0, 1e9));
    else if (a == "--stats") o.stats = v;
    else return Usage("unknown option " + a);
  }
  if (o.port == 0) return Usage("--port is required");

  // from_sim receives on P+1 and sends to the simulator at P; from_fsw receives on P+2 and sends to
  // flight_sw at P+3. Each forwards through the other's socket, so the source address is the one the
  // receiver talks to.
  Direction to_sim, to_fsw;
  const int sim_side = Bind(o.port + 1), fsw_side = Bind(o.port + 2);
  if (sim_side < 0 || fsw_side < 0) {
    std::fprintf(stderr, "link_mitm: cannot bind 127.0.0.1:%d/%d: %s\n", o.port + 1, o.port + 2, std::strerror(errno));
    return 3;
  }
  to_sim.fd = sim_side;
  to_sim.to.sin_family = AF_INET;
  to_sim.to.sin_port = htons(static_cast<std::uint16_t>(o.port));
  to_sim.to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  to_fsw.fd = fsw_side;
  to_fsw.to = to_sim.to;
  to_fsw.to.sin_port = htons(static_cast<std::uint16_t>(o.port + 3));
  std::signal(SIGTERM, OnSignal);
  std::signal(SIGINT, OnSignal);

  std::mt19937_64 rng(static_cast<std::uint64_t>(o.seed));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Counters c;
  std::deque<std::vector<std::uint8_t>> commands;  // the last few command datagrams (as received)
  std::deque<std::pair<TimeNs, std::vector<std::uint8_t>>> frames;  // sensor frames, last 6 s (as sent on)
  std::optional<msg::SensorFrame> last_frame;
  std::vector<std::vector<std::uint8_t>> held_commands;
  std::deque<std::pair<TimeNs, std::vector<std::uint8_t>>> replays;  // due time, bytes as received
  std::deque<std::pair<TimeNs, std::vector<std::uint8_t>>> frame_replays;
  std::deque<std::vector<std::uint8_t>> sensor_raw;  // the last few sensor frame datagrams (as received)
  bool first_seen = false;
  TimeNs t0 = 0, last_release = 0;
  bool forged = false, old_sent = false, end_sent = false;

  const auto forward = [&](Direction& d, const std::vector<std::uint8_t>& raw, std::uint64_t& count) {
    std::vector<std::uint8_t> out = d.Renumber(raw);
    if (out.empty()) return out;
    ++count;
    if (o.swap > 0 && !d.held && u01(rng) < o.swap) {
      d.held = out;  // goes after the next one
      return out;
    }
    d.SendRaw(out);
    if (d.held) {
      d.SendRaw(*d.held);
      d.held.reset();
      ++c.swapped;
    }
    return out;
  };

  std::vector<std::uint8_t> buf(65536);
  while (g_stop == 0) {
    pollfd pfd[2] = {{sim_side, POLLIN, 0}, {fsw_side, POLLIN, 0}};
    (void)::poll(pfd, 2, 2);
    const TimeNs now = MonotonicNowNs();
    const double t_s = first_seen ? NsToSeconds(now - t0) : 0.0;
    // From the simulator: sensor frames to flight_sw.
    if ((pfd[0].revents & POLLIN) != 0) {
      const ssize_t n = ::recv(sim_side, buf.data(), buf.size(), 0);
      if (n > 0) {
        const std::vector<std::uint8_t> raw(buf.begin(), buf.begin() + n);
        if (!first_seen) {
          first_seen = true;
          t0 = now;
        }
        const std::optional<AnyMessage> m = FirstMessage(raw);
        const auto* sf = m ? std::get_if<msg::SensorFrame>(&*m) : nullptr;
        if (sf != nullptr && o.future_frames_at && t_s >= *o.future_frames_at && t_s < *o.future_frames_at + 1.0) {
          msg::SensorFrame ahead = *sf;
          ahead.step += 300;  // another run's frame, 300 steps ahead
          to_fsw.SendRaw(to_fsw.Encode(ahead));
          ++c.future_frames;
        }
        const bool substitute = sf != nullptr && sf->end_of_run == 0 && sensor_raw.size() >= 2 &&
                                o.substitute_frames > 0 && u01(rng) < o.substitute_frames;
        const std::vector<std::uint8_t> sent = substitute ? forward(to_fsw, sensor_raw[sensor_raw.size() - 2],
                                                                    c.substituted_frames)
                                                          : forward(to_fsw, raw, c.to_fsw);
        if (sf != nullptr && sf->end_of_run != 0 && o.after_end && last_frame) {
          to_fsw.SendRaw(to_fsw.Encode(*last_frame));  // behind the end, in the same drain
          ++c.after_end;
        }
        if (sf != nullptr && sf->end_of_run == 0) {
          if (sensor_raw.size() >= 2 && o.replay_frames > 0 && u01(rng) < o.replay_frames) {
            const auto delay_ns = static_cast<TimeNs>(u01(rng) * static_cast<double>(o.replay_delay_ms * kNsPerMs));
            frame_replays.emplace_back(now + delay_ns, sensor_raw[sensor_raw.size() - 2]);  // 20 ms old
          }
          sensor_raw.push_back(raw);
          if (sensor_raw.size() > 4) sensor_raw.pop_front();
          last_frame = *sf;
          frames.emplace_back(now, sent);
          while (!frames.empty() && now - frames.front().first > 6 * kNsPerSecond) frames.pop_front();
        }
      }
    }
    // From flight_sw: commands to the simulator.
    if ((pfd[1].revents & POLLIN) != 0) {
      const ssize_t n = ::recv(fsw_side, buf.data(), buf.size(), 0);
      if (n > 0) {
        const std::vector<std::uint8_t> raw(buf.begin(), buf.begin() + n);
        const std::optional<AnyMessage> m = FirstMessage(raw);
        const auto* ac = m ? std::get_if<msg::ActuatorCommand>(&*m) : nullptr;
        if (ac != nullptr && o.future_commands_at && t_s >= *o.future_commands_at && t_s < *o.future_commands_at + 1.0) {
          msg::ActuatorCommand ahead = *ac;
          ahead.step += 300;  // a command for a frame the simulator has not sent
          to_sim.SendRaw(to_sim.Encode(ahead));
          ++c.future_commands;
        }
        if (o.hold_commands_ms > 0) {
          held_commands.push_back(raw);
        } else if (commands.size() >= 2 && o.substitute_commands > 0 && u01(rng) < o.substitute_commands) {
          forward(to_sim, commands[commands.size() - 2], c.substituted);  // the genuine one never arrives
          commands.push_back(raw);
          if (commands.size() > 4) commands.pop_front();
        } else {
          forward(to_sim, raw, c.to_sim);
          if (commands.size() >= 2 && o.replay_commands > 0 && u01(rng) < o.replay_commands) {
            const auto delay_ns = static_cast<TimeNs>(u01(rng) * static_cast<double>(o.replay_delay_ms * kNsPerMs));
            replays.emplace_back(now + delay_ns, commands[commands.size() - 2]);  // 20 ms old
          }
          commands.push_back(raw);
          if (commands.size() > 4) commands.pop_front();
        }
      }
    }
    while (!frame_replays.empty() && now >= frame_replays.front().first) {
      forward(to_fsw, frame_replays.front().second, c.replayed_frames);
      frame_replays.pop_front();
    }
    while (!replays.empty() && now >= replays.front().first) {
      forward(to_sim, replays.front().second, c.replayed);
      replays.pop_front();
    }
    if (o.hold_commands_ms > 0 && now - last_release >= o.hold_commands_ms * kNsPerMs) {
      last_release = now;
      for (const auto& raw : held_commands) forward(to_sim, raw, c.to_sim);
      if (!held_commands.empty()) ++c.held_releases;
      held_commands.clear();
    }
    if (!first_seen || !last_frame) continue;
    if (o.forge_jump_at && !forged && t_s >= *o.forge_jump_at) {
      forged = true;
      const std::uint16_t keep = to_fsw.seq;
      to_fsw.seq = static_cast<std::uint16_t>(keep + 30000U);
      to_fsw.SendRaw(to_fsw.Encode(*last_frame));  // a valid frame whose number jumps 30000 ahead
      to_fsw.seq = keep;
      ++c.forged_jumps;
    }
    if (o.old_frame_at && !old_sent && t_s >= *o.old_frame_at && !frames.empty() &&
        now - frames.front().first >= 5 * kNsPerSecond) {
      old_sent = true;
      to_fsw.SendRaw(frames.front().second);  // its bytes of 5 s ago, its sequence number of then
      ++c.old_frames;
    }
    if (o.stale_end_at && !end_sent && t_s >= *o.stale_end_at) {
      end_sent = true;
      msg::SensorFrame end = *last_frame;
      end.end_of_run = 1;
      end.step = static_cast<std::uint32_t>(static_cast<long>(end.step) + o.stale_end_offset);
      to_fsw.SendRaw(to_fsw.Encode(end));
      ++c.stale_ends;
    }
  }
  const std::string json = "{\"to_fsw\": " + std::to_string(c.to_fsw) + ", \"to_sim\": " + std::to_string(c.to_sim) +
                           ", \"replayed\": " + std::to_string(c.replayed) +
                           ", \"replayed_frames\": " + std::to_string(c.replayed_frames) +
                           ", \"substituted\": " + std::to_string(c.substituted) +
                           ", \"substituted_frames\": " + std::to_string(c.substituted_frames) +
                           ", \"swapped\": " + std::to_string(c.swapped) +
                           ", \"forged_jumps\": " + std::to_string(c.forged_jumps) +
                           ", \"old_frames\": " + std::to_string(c.old_frames) +
                           ", \"stale_ends\": " + std::to_string(c.stale_ends) +
                           ", \"future_frames\": " + std::to_string(c.future_frames) +
                           ", \"future_commands\": " + std::to_string(c.future_commands) +
                           ", \"after_end\": " + std::to_string(c.after_end) +
                           ", \"held_releases\": " + std::to_string(c.held_releases) + "}\n";
  if (o.stats.empty()) {
    std::fputs(json.c_str(), stdout);
  } else if (FILE* f = std::fopen(o.stats.c_str(), "w")) {
    std::fputs(json.c_str(), f);
    std::fclose(f);
  }
  return 0;
}
