// line_emulator: an RS232 line between the two SVF processes (facility/line/line_model.hpp does
// the line; this file only moves bytes and reads the clock). One thread, ppoll() until the next
// byte is due or a process sends.
//   UDP: line_emulator --line baud=115200 --udp SIM_PORT:SIM_SIDE:FSW_SIDE:FSW_PORT --stats F
//        vehicle_sim --link udp://127.0.0.1:SIM_PORT:SIM_SIDE, flight_sw --link udp://127.0.0.1:FSW_PORT:FSW_SIDE
//        (datagram boundaries are kept: a datagram is delivered when its last byte arrives)
//   pty: line_emulator --line ... --pty DIR --stats F: DIR/tty_sim and DIR/tty_fsw are the two
//        processes' serial ports (byte stream, delivered as the bytes arrive)
// SIGTERM/SIGINT end it: the counters go to --stats FILE (JSON) and it exits 0.
// Exit codes (docs/exit_codes.md): 0 ok, 2 bad option or port in use, 3 I/O fault.
#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/cli/command_line.hpp"
#include "common/cli/validators.hpp"
#include "facility/line/line_model.hpp"

namespace {

using fsvf::TimeNs;
using fsvf::line::LineDirection;
using fsvf::line::LineParams;
using fsvf::line::LineStats;

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int /*sig*/) { g_stop = 1; }

TimeNs NowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct Fault : std::runtime_error {
  int code;
  Fault(const std::string& what, int c) : std::runtime_error(what), code(c) {}
};

int UdpSocket(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw Fault(std::string("socket: ") + std::strerror(errno), 3);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    throw Fault("--udp: cannot bind 127.0.0.1:" + std::to_string(port) + ": " + std::strerror(errno), 2);
  }
  return fd;
}

sockaddr_in Loopback(int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

// A pty pair whose slave is raw (what a serial port opened by the link looks like); the slave stays
// open here too until its process is heard from, so the master never reads EIO while the process
// opens its end. After that a hang-up of the master is the process closing its port (it ended or
// was killed), and the emulator passes it on: it closes the other process's pty, which then sees
// its peer close as it would on a direct pty pair.
struct Pty {
  int master = -1;
  int slave = -1;
  std::string name;
};
Pty OpenPty() {
  Pty p;
  char name[256] = {};
  termios t{};
  cfmakeraw(&t);
  if (::openpty(&p.master, &p.slave, name, &t, nullptr) != 0) throw Fault(std::string("openpty: ") + std::strerror(errno), 3);
  p.name = name;
  ::fcntl(p.master, F_SETFL, ::fcntl(p.master, F_GETFL) | O_NONBLOCK);
  ::fcntl(p.master, F_SETFD, FD_CLOEXEC);
  ::fcntl(p.slave, F_SETFD, FD_CLOEXEC);
  return p;
}

nlohmann::json ToJson(const LineStats& s) {
  const std::int64_t queued = s.chunks_queued;
  return {{"chunks_in", s.chunks_in},
          {"bytes_in", s.bytes_in},
          {"bytes_out", s.bytes_out},
          {"bits_flipped", s.bits_flipped},
          {"bytes_dropped", s.bytes_dropped},
          {"bytes_overflow", s.bytes_overflow},
          {"queue_delay_max_s", s.queue_delay_max_s},
          {"queue_delay_mean_s", queued > 0 ? nlohmann::json(s.queue_delay_sum_s / static_cast<double>(queued))
                                            : nlohmann::json(nullptr)},
          {"queue_depth_max_bytes", s.queue_depth_max}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"line_emulator: an RS232 line (baud, bit errors, drops, latency, jitter) between the SVF processes"};
  fsvf::ShowDefaults(app);
  std::string line_text, udp_text, pty_dir, stats_path, ready_path;
  app.add_option("--line", line_text, "baud=921600,ber=1e-6,drop=0,latency_ms=0.5,jitter_ms=0.2,queue_bytes=4096,seed=1")
      ->required();
  app.add_option("--udp", udp_text, "SIM_PORT:SIM_SIDE:FSW_SIDE:FSW_PORT (the processes' ports and the emulator's)");
  app.add_option("--pty", pty_dir, "create DIR/tty_sim and DIR/tty_fsw (the processes' serial ports)");
  app.add_option("--stats", stats_path, "JSON counters written at exit")->required()->check(fsvf::cli::WritableFile());
  app.add_option("--ready", ready_path, "file written once the line is up (ports bound, ptys linked)");
  fsvf::AddVersionFlag(app, "line_emulator");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  if (udp_text.empty() == pty_dir.empty()) {
    std::cerr << "line_emulator: exactly one of --udp or --pty is required (see --help)\n";
    return 2;
  }
  LineParams params;
  try {
    params = fsvf::line::ParseLineParams(line_text);
  } catch (const std::invalid_argument& e) {
    std::cerr << "line_emulator: --line " << line_text << ": " << e.what() << '\n';
    return 2;
  }
  int ports[4] = {0, 0, 0, 0};
  if (!udp_text.empty()) {
    char tail = 0;
    if (std::sscanf(udp_text.c_str(), "%d:%d:%d:%d%c", &ports[0], &ports[1], &ports[2], &ports[3], &tail) != 4) {
      std::cerr << "line_emulator: --udp " << udp_text << ": expected SIM_PORT:SIM_SIDE:FSW_SIDE:FSW_PORT\n";
      return 2;
    }
    for (int p : ports) {
      if (p < 1 || p > 65535) {
        std::cerr << "line_emulator: --udp " << udp_text << ": port " << p << " is not in 1..65535\n";
        return 2;
      }
    }
  }

  struct sigaction sa{};
  sa.sa_handler = OnSignal;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  sigset_t block, unblocked;
  sigemptyset(&block);
  sigaddset(&block, SIGTERM);
  sigaddset(&block, SIGINT);
  sigprocmask(SIG_BLOCK, &block, &unblocked);  // delivered only inside ppoll: no lost wake-up

  // Direction 0: simulator -> flight software; 1: flight software -> simulator.
  LineDirection dir[2] = {LineDirection(params, 0), LineDirection(params, 1)};
  std::int64_t write_errors = 0, bytes_not_written = 0;
  const bool udp = !udp_text.empty();
  int in_fd[2] = {-1, -1};   // where each direction's bytes come from
  int out_fd[2] = {-1, -1};  // where they go
  int own_slave[2] = {-1, -1};  // pty: the emulator's copy of each process's slave, until it is heard
  int closed_dir = -1;          // pty: the direction whose process closed its port (passed on once
                                // the line has delivered what that process sent before)
  sockaddr_in dest[2]{};
  try {
    if (udp) {
      const int sim_side = UdpSocket(ports[1]);
      const int fsw_side = UdpSocket(ports[2]);
      in_fd[0] = sim_side;
      out_fd[0] = fsw_side;
      dest[0] = Loopback(ports[3]);
      in_fd[1] = fsw_side;
      out_fd[1] = sim_side;
      dest[1] = Loopback(ports[0]);
    } else {
      std::error_code ec;
      std::filesystem::create_directories(pty_dir, ec);
      const Pty sim = OpenPty();
      const Pty fsw = OpenPty();
      for (const auto& [link, pty] : {std::pair{"tty_sim", sim}, std::pair{"tty_fsw", fsw}}) {
        const std::string path = pty_dir + "/" + link;
        std::filesystem::remove(path, ec);
        std::filesystem::create_symlink(pty.name, path, ec);
        if (ec) throw Fault("--pty: cannot link " + path + ": " + ec.message(), 2);
      }
      in_fd[0] = sim.master;
      out_fd[0] = fsw.master;
      in_fd[1] = fsw.master;
      out_fd[1] = sim.master;
      own_slave[0] = sim.slave;
      own_slave[1] = fsw.slave;
    }
    if (!ready_path.empty()) std::ofstream(ready_path) << "ready\n";
  } catch (const Fault& f) {
    std::cerr << "line_emulator: " << f.what() << '\n';
    return f.code;
  }

  std::vector<std::uint8_t> buf(65536);
  while (g_stop == 0) {
    const TimeNs now = NowNs();
    for (int d = 0; d < 2; ++d) {
      if (udp) {
        for (const auto& chunk : dir[d].PopChunks(now)) {
          if (chunk.empty()) continue;
          const ssize_t n = ::sendto(out_fd[d], chunk.data(), chunk.size(), 0,
                                     reinterpret_cast<const sockaddr*>(&dest[d]), sizeof dest[d]);
          if (n < 0) ++write_errors;  // e.g. ECONNREFUSED: the process is not up yet (a lost datagram)
        }
      } else {
        const auto bytes = dir[d].PopBytes(now);
        if (!bytes.empty()) {
          const ssize_t n = ::write(out_fd[d], bytes.data(), bytes.size());
          if (n < static_cast<ssize_t>(bytes.size())) {
            ++write_errors;  // a full pty (the reader stalled): the bytes are lost, as on a wire
            bytes_not_written += static_cast<std::int64_t>(bytes.size()) - std::max<ssize_t>(n, 0);
          }
        }
      }
    }
    if (closed_dir >= 0 && !dir[closed_dir].NextArrival(udp)) {
      // Everything the closed process sent is through: pass the hang-up on, as a direct pty pair's
      // other end would see it.
      ::close(in_fd[0]);
      ::close(in_fd[1]);
      std::cerr << "line_emulator: " << (closed_dir == 0 ? "vehicle_sim" : "flight_sw")
                << " closed its port: closing the other one\n";
      break;
    }
    TimeNs wait_ns = 1'000'000'000;
    for (auto& d : dir) {
      if (const auto t = d.NextArrival(udp)) wait_ns = std::min(wait_ns, std::max<TimeNs>(0, *t - NowNs()));
    }
    // A closed port is not polled again (its hang-up would wake every poll).
    pollfd fds[2] = {{closed_dir == 0 ? -1 : in_fd[0], POLLIN, 0}, {closed_dir == 1 ? -1 : in_fd[1], POLLIN, 0}};
    const timespec ts{static_cast<time_t>(wait_ns / 1'000'000'000), static_cast<long>(wait_ns % 1'000'000'000)};
    const int r = ::ppoll(fds, 2, &ts, &unblocked);
    if (r < 0) {
      if (errno == EINTR) continue;
      std::cerr << "line_emulator: ppoll: " << std::strerror(errno) << '\n';
      break;
    }
    for (int d = 0; d < 2; ++d) {
      if ((fds[d].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      for (;;) {  // drain: every datagram (or every byte) that is waiting enters the line now
        const ssize_t n = udp ? ::recv(in_fd[d], buf.data(), buf.size(), 0) : ::read(in_fd[d], buf.data(), buf.size());
        if (n > 0) {
          if (!udp && own_slave[d] >= 0) {  // the process is up on its port: its hang-up will be real
            ::close(own_slave[d]);
            own_slave[d] = -1;
          }
          dir[d].Push(NowNs(), std::vector<std::uint8_t>(buf.begin(), buf.begin() + n));
          continue;
        }
        if (!udp && own_slave[d] < 0 && closed_dir < 0 && (n == 0 || errno == EIO)) closed_dir = d;
        break;
      }
    }
  }

  nlohmann::json j;
  j["producer"] = "line_emulator";
  j["transport"] = udp ? "udp" : "pty";
  j["line"] = {{"baud", params.baud},        {"ber", params.ber},
               {"drop", params.drop},        {"latency_s", params.latency_s},
               {"jitter_s", params.jitter_s}, {"queue_bytes", params.queue_bytes},
               {"seed", params.seed},        {"bits_per_byte", 10}};
  j["sim_to_fsw"] = ToJson(dir[0].Stats());
  j["fsw_to_sim"] = ToJson(dir[1].Stats());
  j["closed_by"] = closed_dir < 0 ? nlohmann::json(nullptr) : nlohmann::json(closed_dir == 0 ? "vehicle_sim" : "flight_sw");
  j["write_errors"] = write_errors;
  j["bytes_not_written"] = bytes_not_written;
  std::ofstream out(stats_path);
  out << j.dump(2) << '\n';
  out.close();
  if (!out) {
    std::cerr << "line_emulator: cannot write " << stats_path << '\n';
    return 3;
  }
  return 0;
}
