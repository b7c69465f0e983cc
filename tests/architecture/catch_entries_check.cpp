// The suite runs what it lists: every ctest entry of a Catch2 test executable runs exactly one test
// case, and every test case of every test executable has exactly one entry.
//
//   catch_entries_check --ctest CTEST --build-dir BUILD
//
// Reads the test executables from BUILD/modules.tsv (kind "test"), ctest's own view of the entries
// (`ctest --show-only=json-v1`), and each executable's list of test cases (`--list-test-names-only`).
// For each entry: the command is `EXE SPEC -w NoTests` (a spec that selects nothing fails), and
// `EXE --list-test-names-only SPEC` selects one test case, the one the entry is named after.
// Prints the counts; exit 0 when all hold, 1 when one does not, 2 on usage, 3 when a tool fails.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

struct Captured {
  int status = -1;  ///< exit code, or -1 when the process did not exit normally
  std::string out;
};

/// Runs argv (no shell: test names carry every character) and captures its standard output.
Captured Run(const std::vector<std::string>& argv) {
  Captured c;
  int fd[2];
  if (pipe(fd) != 0) return c;
  const pid_t pid = fork();
  if (pid < 0) return c;
  if (pid == 0) {
    dup2(fd[1], STDOUT_FILENO);
    close(fd[0]);
    close(fd[1]);
    std::vector<char*> args;
    args.reserve(argv.size() + 1);
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  close(fd[1]);
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fd[0], buf, sizeof buf);
    if (n <= 0) break;
    c.out.append(buf, static_cast<std::size_t>(n));
  }
  close(fd[0]);
  int st = 0;
  waitpid(pid, &st, 0);
  c.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return c;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string l;
  while (std::getline(in, l)) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    if (!l.empty()) out.push_back(l);
  }
  return out;
}

struct Entry {
  std::string name;  ///< the ctest name
  std::vector<std::string> args;  ///< after the executable
};

}  // namespace

int main(int argc, char** argv) {
  std::string ctest, build;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--ctest" || a == "--build-dir") && i + 1 < argc) {
      (a == "--ctest" ? ctest : build) = argv[++i];
    } else if (a == "--help" || a == "-h") {
      std::cout << "catch_entries_check: every ctest entry of a Catch2 executable runs exactly one test case\n"
                   "usage: catch_entries_check --ctest CTEST --build-dir BUILD\n"
                   "exit 0 all hold, 1 one does not, 2 usage, 3 a tool fails\n";
      return 0;
    } else if (a == "--version") {
      std::cout << "catch_entries_check " << FSVF_VERSION << " (" << FSVF_GIT_REVISION << ")\n";
      return 0;
    } else {
      std::cerr << "catch_entries_check: unknown argument '" << a << "' (see --help)\n";
      return 2;
    }
  }
  if (ctest.empty() || build.empty()) {
    std::cerr << "catch_entries_check: --ctest and --build-dir are required\n";
    return 2;
  }
  const auto canonical = [](const std::string& p) { return std::filesystem::weakly_canonical(p).string(); };
  build = canonical(build);

  // The test executables of the build.
  std::map<std::string, std::string> exe_target;  // path -> target name
  {
    std::ifstream f(build + "/modules.tsv");
    if (!f) {
      std::cerr << "catch_entries_check: cannot open " << build << "/modules.tsv\n";
      return 3;
    }
    std::string line;
    while (std::getline(f, line)) {
      std::istringstream l(line);
      std::string kind, name;
      std::getline(l, kind, '\t');
      std::getline(l, name, '\t');
      if (kind == "test") exe_target[build + "/bin/" + name] = name;
    }
  }

  // ctest's view of the entries.
  const Captured shown = Run({ctest, "--test-dir", build, "--show-only=json-v1"});
  if (shown.status != 0) {
    std::cerr << "catch_entries_check: ctest --show-only=json-v1 failed (" << shown.status << ")\n";
    return 3;
  }
  const nlohmann::json j = nlohmann::json::parse(shown.out, nullptr, false);
  if (j.is_discarded() || !j.contains("tests")) {
    std::cerr << "catch_entries_check: ctest printed no test list\n";
    return 3;
  }
  std::map<std::string, std::vector<Entry>> by_exe;
  std::size_t entries_total = 0, not_built = 0;
  for (const auto& t : j["tests"]) {
    ++entries_total;
    const std::string name = t.value("name", "");
    if (name.find(":NOT_BUILT") != std::string::npos) ++not_built;
    if (!t.contains("command")) continue;
    const auto& cmd = t["command"];
    for (std::size_t i = 0; i < cmd.size(); ++i) {
      const std::string a = canonical(cmd[i].get<std::string>());
      if (exe_target.count(a) != 0) {
        Entry e{name, {}};
        for (std::size_t k = i + 1; k < cmd.size(); ++k) e.args.push_back(cmd[k].get<std::string>());
        by_exe[a].push_back(e);
        break;
      }
    }
  }

  std::size_t cases_total = 0, catch_entries = 0;
  std::vector<std::string> problems;
  for (const auto& [exe, target] : exe_target) {
    const Captured listed = Run({exe, "--list-test-names-only"});
    const std::vector<std::string> names = Lines(listed.out);
    cases_total += names.size();
    const std::set<std::string> all(names.begin(), names.end());
    if (all.size() != names.size()) problems.push_back(target + ": two test cases have the same name");
    const auto it = by_exe.find(exe);
    if (it == by_exe.end()) {
      problems.push_back(target + ": " + std::to_string(names.size()) + " test cases and no ctest entry");
      continue;
    }
    const std::string prefix = target + ":";
    std::set<std::string> covered;
    for (const Entry& e : it->second) {
      ++catch_entries;
      if (e.args.size() != 3 || e.args[1] != "-w" || e.args[2] != "NoTests") {
        problems.push_back("'" + e.name + "': not run as 'EXE SPEC -w NoTests' (a spec that selects nothing would pass)");
        continue;
      }
      const std::vector<std::string> sel = Lines(Run({exe, "--list-test-names-only", e.args[0]}).out);
      const std::string expect = e.name.rfind(prefix, 0) == 0 ? e.name.substr(prefix.size()) : e.name;
      if (sel.size() != 1 || sel[0] != expect) {
        std::string got;
        for (const auto& s : sel) got += (got.empty() ? "" : " | ") + s;
        problems.push_back("'" + e.name + "': its spec selects " + std::to_string(sel.size()) +
                           " test case(s) [" + got + "], not the one it is named after");
        continue;
      }
      if (!covered.insert(expect).second) problems.push_back("'" + e.name + "': two entries run the same test case");
    }
    for (const auto& n : all) {
      if (covered.count(n) == 0) problems.push_back(target + ": test case '" + n + "' has no ctest entry that runs it");
    }
  }
  if (not_built > 0) problems.push_back(std::to_string(not_built) + " test executable(s) not built");

  std::printf("ctest entries: %zu (%zu of Catch2 test executables), %zu test executables, %zu test cases\n",
              entries_total, catch_entries, exe_target.size(), cases_total);
  for (const auto& p : problems) std::printf("FAIL %s\n", p.c_str());
  if (!problems.empty()) return 1;
  std::printf("ok: each of the %zu Catch2 entries runs exactly one test case, and each test case has one entry\n",
              catch_entries);
  return 0;
}
