#include "facility/campaign/runner.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

#include "common/config/config_node.hpp"
#include "common/run/run_record.hpp"
#include "facility/campaign/result.hpp"

namespace fsvf::campaign {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool Contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

struct Worker {
  pid_t pid = -1;
  int to_fd = -1, from_fd = -1;
  int row = -1;  // row in flight, -1 idle
  Clock::time_point started;
  std::string buffer;
};

void WorkerLoop(const std::vector<Scenario>& rows, const RunOptions& o, int in_fd, int out_fd) {
  std::string buf;
  char c = 0;
  for (;;) {
    const ssize_t n = read(in_fd, &c, 1);
    if (n <= 0) _exit(0);  // parent gone or done
    if (c != '\n') {
      buf += c;
      continue;
    }
    const int i = std::stoi(buf);
    buf.clear();
    const Scenario& s = rows[static_cast<std::size_t>(i)];
    if (Contains(o.inject_crash, s.id)) raise(SIGSEGV);
    if (Contains(o.inject_hang, s.id)) std::this_thread::sleep_for(std::chrono::hours(1));
    std::string status;
    nlohmann::json r;
    try {
      if (o.facility == "svf-lockstep") {
        // The FES row beside it (the reference the report compares with), unless already flown.
        std::string err;
        if (!ReadResult(o.out_dir, s.id, err)) {
          RunOptions fes = o;
          fes.facility = "fes";
          WriteResult(o.out_dir, s.id, FlyRow(s, fes));
        }
        r = FlySvfRow(s, o);
      } else {
        r = FlyRow(s, o);
      }
      status = r["status"].get<std::string>();
      WriteResult(o.out_dir, ResultKey(s.id, o.facility), r);
    } catch (const std::exception& e) {
      status = "errored";
      try {
        WriteResult(o.out_dir, ResultKey(s.id, o.facility),
                    ErroredResult(s, std::string("facility fault: ") + e.what(), 0.0, o.facility));
      } catch (const std::exception&) {  // the merge then reports "no result"
      }
    }
    const std::string line = std::to_string(i) + " " + status + "\n";
    if (write(out_fd, line.data(), line.size()) < 0) _exit(3);
  }
}

void Spawn(Worker& w, const std::vector<Scenario>& rows, const RunOptions& o, std::vector<Worker>& all) {
  int down[2], up[2];
  if (pipe(down) != 0 || pipe(up) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    for (const Worker& other : all) {  // a worker holds only its own pipes
      if (other.to_fd >= 0) close(other.to_fd);
      if (other.from_fd >= 0) close(other.from_fd);
    }
    close(down[1]);
    close(up[0]);
    WorkerLoop(rows, o, down[0], up[1]);
    _exit(0);
  }
  close(down[0]);
  close(up[1]);
  w.pid = pid;
  w.to_fd = down[1];
  w.from_fd = up[0];
  w.row = -1;
  w.buffer.clear();
}

void Retire(Worker& w, bool kill_it) {
  if (w.pid <= 0) return;
  if (kill_it) kill(w.pid, SIGKILL);
  close(w.to_fd);
  close(w.from_fd);
  int st = 0;
  waitpid(w.pid, &st, 0);
  w = Worker{};
}

std::string DeathReason(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return "worker killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  if (WIFEXITED(status)) return "worker exited with code " + std::to_string(WEXITSTATUS(status));
  return "worker lost";
}

}  // namespace

namespace {

// Starts argv[0] with its output in `log`; the child dies with its parent (a worker killed on a
// timeout takes its SVF processes along).
pid_t Start(const std::vector<std::string>& argv, const std::string& log) {
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid != 0) return pid;
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  std::FILE* f = std::fopen(log.c_str(), "w");
  if (f != nullptr) {
    dup2(fileno(f), STDOUT_FILENO);
    dup2(fileno(f), STDERR_FILENO);
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  execv(args[0], args.data());
  _exit(127);
}

int Wait(pid_t pid) {
  int st = 0;
  if (waitpid(pid, &st, 0) < 0) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

std::string Tail(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) return "";
  std::string text;
  char buf[512];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  std::fclose(f);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  const std::size_t nl = text.rfind('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

}  // namespace

nlohmann::json FlySvfRow(const Scenario& s, const RunOptions& o) {
  namespace fs = std::filesystem;
  const auto t0 = Clock::now();
  const fs::path bin = fs::read_symlink("/proc/self/exe").parent_path();
  const fs::path dir = fs::path(o.out_dir) / "svf" / s.id;
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  // The same mission for all three processes: overrides, the row's vehicle (as a mission key: the
  // SVF executables take the vehicle from the file) and the seed.
  std::vector<std::string> mission = {"--mission", s.base};
  for (const std::string& ov : s.overrides) mission.insert(mission.end(), {"--set", ov});
  mission.insert(mission.end(), {"--set", "vehicle=" + fs::absolute(s.vehicle_file).lexically_normal().string(),
                                 "--seed", std::to_string(s.seed)});
  const std::string link = "udp://127.0.0.1:" + std::to_string(48000 + 2 * (s.index % 4000));
  auto side = [&](const char* exe, const char* name) {
    std::vector<std::string> a = {(bin / exe).string()};
    a.insert(a.end(), mission.begin(), mission.end());
    a.insert(a.end(), {"--link", link, "--mode", "lockstep", "--out", (dir / name).string(), "--peer-timeout-s", "30"});
    return a;
  };
  const pid_t sim = Start(side("vehicle_sim", "vehicle_sim"), (dir / "vehicle_sim.out").string());
  const pid_t fsw = Start(side("flight_sw", "flight_sw"), (dir / "flight_sw.out").string());
  const int rc_sim = Wait(sim), rc_fsw = Wait(fsw);
  if (rc_sim == 2 || rc_fsw == 2 || rc_sim > 3 || rc_fsw > 3) {
    const std::string why = rc_sim != 0 && rc_sim != 1 ? Tail((dir / "vehicle_sim.out").string())
                                                         : Tail((dir / "flight_sw.out").string());
    return ErroredResult(s, "svf: vehicle_sim exit " + std::to_string(rc_sim) + ", flight_sw exit " +
                                std::to_string(rc_fsw) + ": " + why, Since(t0), o.facility);
  }
  std::vector<std::string> verdict = {(bin / "svf_verdict").string()};
  verdict.insert(verdict.end(), mission.begin(), mission.end());
  verdict.insert(verdict.end(), {"--vehicle-run", (dir / "vehicle_sim").string(), "--fsw-run",
                                 (dir / "flight_sw").string(), "--out", dir.string()});
  const int rc_verdict = Wait(Start(verdict, (dir / "svf_verdict.out").string()));
  if (!fs::exists(dir / "summary.json") || rc_verdict == 2 || rc_verdict > 3) {
    return ErroredResult(s, "svf: svf_verdict exit " + std::to_string(rc_verdict) + ": " +
                                Tail((dir / "svf_verdict.out").string()), Since(t0), o.facility);
  }
  facility::FesResult r;
  try {
    r.record = run::ReadSummary(dir / "summary.json");
  } catch (const std::exception& e) {
    return ErroredResult(s, std::string("svf: ") + e.what(), Since(t0), o.facility);
  }
  if (r.record.fsw) {  // the solves as flight_sw saw them (Table 1 per facility)
    for (const run::PlanOutcome& p : r.record.fsw->plans) {
      fsw::PlanRecord pr;
      pr.id = p.id;
      pr.reason = p.reason;
      pr.status = p.applied ? "success" : p.what;
      pr.kind = p.applied ? p.what : "";
      pr.solve_ms = p.solve_ms;
      pr.iterations = p.iterations;
      pr.applied = p.applied;
      r.solves.push_back(pr);
    }
  }
  nlohmann::json j = FlownResult(s, r, Since(t0), o.facility);
  j.erase("cost_s");
  j["run_folder"] = dir.string();
  return j;
}

nlohmann::json FlyRow(const Scenario& s, const RunOptions& o, const std::string& run_dir) {
  const auto t0 = Clock::now();
  std::vector<ConfigOverride> overrides;
  for (const std::string& text : s.overrides) overrides.push_back(ParseOverride(text));
  overrides.push_back(SeedOverride(std::to_string(s.seed)));
  facility::MissionFile m;
  try {
    m = facility::LoadMissionFile(s.base, s.vehicle_file, overrides);
  } catch (const std::exception& e) {
    return ErroredResult(s, std::string("bad scenario input: ") + e.what(), Since(t0), o.facility);
  }
  const double load_s = Since(t0);
  try {
    facility::FesOptions fo;
    fo.out_dir = run_dir;  // empty: in memory
    fo.plot = !run_dir.empty();
    // The run folder says which row it is (summary.json details.campaign, the plots' titles).
    fo.campaign_row = {{"id", s.id}, {"class", s.cls}, {"variant", s.variant}, {"campaign_folder", o.out_dir}};
    facility::FesResult r = facility::RunFes(m, fo);
    nlohmann::json j = FlownResult(s, r, Since(t0), o.facility);
    j["cost_s"]["load"] = load_s;
    if (!run_dir.empty()) j["run_folder"] = run_dir;
    const bool failed = j["status"] != "passed";
    const bool sample = !failed && o.sample_folders > 0 && s.index % std::max(1, 2576 / o.sample_folders) == 0;
    if (run_dir.empty() && ((failed && o.failure_folders) || sample)) {
      // The run folder of a failure (with its plots) or a sample: fly again writing it; the digest
      // must not change.
      fo.out_dir = o.out_dir + "/runs/" + s.id;
      fo.plot = failed;
      const facility::FesResult again = facility::RunFes(m, fo);
      j["run_folder"] = fo.out_dir;
      if (again.record.command_digest != r.record.command_digest) {
        j["status"] = "errored";
        j["reason"] = "non-deterministic: digest " + *r.record.command_digest + " then " +
                      again.record.command_digest.value_or("none");
      }
    }
    j["wall_s"] = Since(t0);
    return j;
  } catch (const std::exception& e) {
    return ErroredResult(s, std::string("facility fault: ") + e.what(), Since(t0), o.facility);
  }
}

RunCounts RunRows(const std::vector<Scenario>& rows, const RunOptions& o) {
  namespace fs = std::filesystem;
  fs::create_directories(o.out_dir + "/results");
  RunCounts c;
  c.total = static_cast<int>(rows.size());
  const auto t0 = Clock::now();
  std::vector<int> todo;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::string err;
    const auto prev = o.resume ? ReadResult(o.out_dir, ResultKey(rows[i].id, o.facility), err) : std::nullopt;
    if (prev && (*prev)["status"] != "errored") {  // errored rows are infrastructure: run again
      ++c.skipped;
      continue;
    }
    todo.push_back(static_cast<int>(i));
  }
  signal(SIGPIPE, SIG_IGN);
  const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(todo.size())));
  std::vector<Worker> workers(static_cast<std::size_t>(todo.empty() ? 0 : jobs));
  for (Worker& w : workers) Spawn(w, rows, o, workers);
  std::size_t next = 0;
  int done = 0;
  double last_print = -1.0;
  auto record = [&](const std::string& status) {
    ++done;
    if (status == "passed") ++c.passed;
    else if (status == "failed") ++c.failed;
    else ++c.errored;
  };
  auto progress = [&](bool force, const std::string& row_id, const std::string& status) {
    const double t = Since(t0);
    const double rate = t > 0 ? done / t : 0.0;
    const int left = static_cast<int>(todo.size()) - done;
    const double eta = rate > 0 ? left / rate : 0.0;
    char line[256];
    std::snprintf(line, sizeof line, "%d/%zu done, %d passed, %d failed, %d errored, %.2f rows/s, ETA %.0f s",
                  done + c.skipped, rows.size(), c.passed, c.failed, c.errored, rate, eta);
    if (o.progress_tty) {
      if (force || t - last_print > 0.2) {
        std::fprintf(stderr, "\r%s   ", line);
        last_print = t;
      }
    } else if (!row_id.empty()) {
      std::fprintf(stderr, "campaign: %s %s (%s)\n", row_id.c_str(), status.c_str(), line);
    }
  };
  auto fail_row = [&](Worker& w, const std::string& reason) {
    const Scenario& s = rows[static_cast<std::size_t>(w.row)];
    WriteResult(o.out_dir, ResultKey(s.id, o.facility), ErroredResult(s, reason, Since(w.started), o.facility));
    record("errored");
    progress(false, s.id, "errored: " + reason);
  };
  while (done < static_cast<int>(todo.size())) {
    for (Worker& w : workers) {  // hand out work
      if (w.pid > 0 && w.row < 0 && next < todo.size()) {
        w.row = todo[next++];
        w.started = Clock::now();
        const std::string line = std::to_string(w.row) + "\n";
        if (write(w.to_fd, line.data(), line.size()) < 0) {
          fail_row(w, "worker pipe closed before the run");
          Retire(w, true);
          Spawn(w, rows, o, workers);
        }
      }
    }
    std::vector<pollfd> fds;
    fds.reserve(workers.size());
    for (const Worker& w : workers) fds.push_back({w.from_fd, POLLIN, 0});
    (void)poll(fds.data(), fds.size(), 100);
    for (std::size_t k = 0; k < workers.size(); ++k) {
      Worker& w = workers[k];
      if (w.pid <= 0) continue;
      if (fds[k].revents & (POLLIN | POLLHUP | POLLERR)) {
        char buf[256];
        const ssize_t n = read(w.from_fd, buf, sizeof buf);
        if (n > 0) {
          w.buffer.append(buf, static_cast<std::size_t>(n));
          std::size_t nl = 0;
          while ((nl = w.buffer.find('\n')) != std::string::npos) {
            const std::string line = w.buffer.substr(0, nl);
            w.buffer.erase(0, nl + 1);
            const std::string status = line.substr(line.find(' ') + 1);
            const Scenario& s = rows[static_cast<std::size_t>(w.row)];
            record(status);
            progress(false, s.id, status);
            w.row = -1;
          }
        } else {  // EOF: the worker died
          int st = 0;
          waitpid(w.pid, &st, 0);
          const std::string why = DeathReason(st);
          close(w.to_fd);
          close(w.from_fd);
          const int row = w.row;
          w = Worker{};
          w.row = row;
          if (row >= 0) fail_row(w, why + " while flying the row");
          w.row = -1;
          if (next < todo.size()) Spawn(w, rows, o, workers);
        }
        continue;
      }
      if (w.row >= 0 && Since(w.started) > o.timeout_s) {
        char why[96];
        std::snprintf(why, sizeof why, "timeout: over the %.0f s wall-clock limit per scenario", o.timeout_s);
        fail_row(w, why);
        Retire(w, true);
        if (next < todo.size()) Spawn(w, rows, o, workers);
      }
    }
    progress(false, "", "");
  }
  for (Worker& w : workers) Retire(w, false);
  if (o.progress_tty) {
    progress(true, "", "");
    std::fprintf(stderr, "\n");
  }
  c.wall_s = Since(t0);
  return c;
}

}  // namespace fsvf::campaign
