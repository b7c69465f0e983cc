// Link bring-up and benchmark tool: handshake, then lockstep ping-pong, JSON statistics on stdout.
//   link_ping --role sim --link pty                      (prints the slave path on stderr)
//   link_ping --role fsw --link pty:/dev/pts/N
//   link_ping --role sim --link serial:/dev/ttyUSB0@921600 --count 1000 --rate 100
// The "sim" side sends SensorFrames (at --rate Hz, 0 = as fast as answered) and waits for the echoed
// ActuatorCommand; the "fsw" side answers every SensorFrame. Exit: 0 ok, 2 bad option or link,
// 3 handshake refused or timed out, 4 link lost during the run.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/cli/command_line.hpp"
#include "common/cli/validators.hpp"
#include "common/config/config_node.hpp"
#include "common/time/monotonic_clock.hpp"
#include "link/link_endpoint.hpp"

using namespace fsvf;
using namespace fsvf::link;

namespace {


nlohmann::json StatsJson(const LinkStats& s) {
  return {{"frames_in", s.frames_in},           {"frames_out", s.frames_out},
          {"bytes_in", s.bytes_in},             {"bytes_out", s.bytes_out},
          {"crc_errors", s.crc_errors},         {"bad_length", s.bad_length},
          {"resyncs", s.resyncs},               {"bytes_discarded", s.bytes_discarded},
          {"frames_lost", s.frames_lost},       {"frames_dropped_out", s.frames_dropped_out},
          {"max_interarrival_us", static_cast<double>(s.max_interarrival_ns) / 1e3}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Link bring-up: handshake and lockstep ping-pong between two link_ping processes."};
  fsvf::ShowDefaults(app);
  std::string role_name = "sim";
  std::string link_text;
  int count = 1000;
  double rate_hz = 0;
  double timeout_s = 10;
  app.add_option("--role", role_name, "sim (sends SensorFrames) or fsw (answers)")
      ->check(CLI::IsMember({"sim", "fsw"}));
  app.add_option("--link", link_text, "udp://HOST:LOCAL:REMOTE | udp://HOST:PORT | serial:/dev/X@BAUD | pty | pty:/dev/pts/N");
  app.add_option("--count", count, "round trips (sim side)")->check(fsvf::cli::IntRange(1, 1000000000));
  app.add_option("--rate", rate_hz, "send rate [Hz], 0 = as fast as answered")->check(fsvf::cli::NonNegative());
  app.add_option("--timeout", timeout_s, "handshake timeout [s]")->check(fsvf::cli::Positive());
  fsvf::AddVersionFlag(app, "link_ping");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  if (link_text.empty()) {
    std::fprintf(stderr, "link_ping: --link is required (see --help)\n");
    return 2;
  }
  const Role role = role_name == "sim" ? Role::kVehicleSim : Role::kFlightSw;
  try {
    LinkEndpoint ep = LinkEndpoint::Open(link_text, {.role = role});
    if (!ep.PtySlavePath().empty()) std::fprintf(stderr, "link_ping: pty slave %s\n", ep.PtySlavePath().c_str());
    const HandshakeOutcome h =
        ep.Handshake({.role = role, .timeout_ns = SecondsToNs(timeout_s)});
    if (!h.Ok()) {
      std::fprintf(stderr, "link_ping: handshake failed: %s\n", h.reason.c_str());
      return 3;
    }
    nlohmann::json out = {{"role", role_name}, {"link", ep.Describe()}};
    if (role == Role::kFlightSw) {
      for (;;) {
        const PollResult r = ep.Poll(kNsPerSecond);
        if (r.status == PollStatus::kMessage) {
          if (const auto* s = std::get_if<msg::SensorFrame>(&r.message)) {
            msg::ActuatorCommand c;
            c.t_ns = s->t_ns;
            c.step = s->step;
            ep.Send(c);
          }
        } else if (r.status != PollStatus::kTimeout) {
          out["end"] = PollStatusName(r.status);  // the simulator side finished or died
          break;
        }
      }
    } else {
      std::vector<double> rtt_us;
      const TimeNs period = rate_hz > 0 ? SecondsToNs(1.0 / rate_hz) : 0;
      const TimeNs t0 = MonotonicNowNs();
      int lost = 0;
      for (int k = 0; k < count; ++k) {
        if (period > 0) SleepUntilMonotonicNs(t0 + k * period);
        msg::SensorFrame s;
        s.t_ns = MonotonicNowNs();
        s.step = static_cast<std::uint32_t>(k);
        ep.Send(s);
        for (;;) {
          const PollResult r = ep.Poll(500 * kNsPerMs);
          if (r.status == PollStatus::kMessage) {
            const auto* c = std::get_if<msg::ActuatorCommand>(&r.message);
            if (c != nullptr && c->step == s.step) {
              rtt_us.push_back(static_cast<double>(MonotonicNowNs() - s.t_ns) / 1e3);
              break;
            }
          } else {
            ++lost;
            if (r.status != PollStatus::kTimeout) {
              out["end"] = PollStatusName(r.status);
              k = count;
            }
            break;
          }
        }
      }
      const double secs = NsToSeconds(MonotonicNowNs() - t0);
      std::sort(rtt_us.begin(), rtt_us.end());
      auto pct = [&](double p) {
        return rtt_us.empty() ? 0.0 : rtt_us[std::min(rtt_us.size() - 1, static_cast<std::size_t>(p * static_cast<double>(rtt_us.size())))];
      };
      out["round_trips"] = rtt_us.size();
      out["unanswered"] = lost;
      out["seconds"] = secs;
      out["rtt_p50_us"] = pct(0.5);
      out["rtt_p99_us"] = pct(0.99);
      out["rtt_max_us"] = rtt_us.empty() ? 0.0 : rtt_us.back();
    }
    out["stats"] = StatsJson(ep.Stats());
    std::printf("%s\n", out.dump(2).c_str());
    // The link ended before the round trips were done: a facility fault (docs/exit_codes.md; was 4).
    return out.contains("end") && role == Role::kVehicleSim ? 3 : 0;
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
