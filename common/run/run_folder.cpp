#include "common/run/run_folder.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <system_error>

namespace fsvf::run {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void Fail(const std::string& dir, const std::string& why) { throw RunFolderError(dir + ": " + why); }

void WriteMarker(const std::string& dir, const std::string& producer) {
  const fs::path marker = fs::path(dir) / kRunFolderMarker;
  std::ofstream out(marker, std::ios::trunc);
  if (!out) Fail(dir, std::string("cannot write in the run folder: ") + std::strerror(errno));
  out << producer << '\n';
  out.close();
  if (!out) Fail(dir, std::string("cannot write in the run folder: ") + std::strerror(errno));
}

// True if `path` lies inside `dir` (both resolved through symlinks as far as they exist).
bool Inside(const std::string& path, const std::string& dir) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(path, ec);
  const fs::path d = fs::weakly_canonical(dir, ec);
  auto pi = p.begin();
  for (auto di = d.begin(); di != d.end(); ++di, ++pi) {
    if (di->empty()) continue;  // trailing separator
    if (pi == p.end() || *pi != *di) return false;
  }
  return true;
}

}  // namespace

RunFolderState PrepareRunFolder(const std::string& dir, const std::string& producer,
                                const std::vector<std::string>& inputs) {
  if (dir.empty()) Fail("''", "empty run folder path");
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) {
    fs::create_directories(dir, ec);
    if (ec) Fail(dir, "cannot create the run folder: " + ec.message());
    WriteMarker(dir, producer);
    return RunFolderState::kCreated;
  }
  if (!fs::is_directory(st)) Fail(dir, "exists and is not a folder");
  fs::directory_iterator it(dir, ec);
  if (ec) Fail(dir, "cannot list the run folder: " + ec.message());
  if (it == fs::directory_iterator()) {
    WriteMarker(dir, producer);
    return RunFolderState::kEmpty;
  }
  const bool holds_run = fs::exists(fs::path(dir) / kRunFolderMarker, ec) ||
                         fs::is_regular_file(fs::path(dir) / "summary.json", ec);
  if (!holds_run) {
    Fail(dir, "the folder is not empty and holds no run (no " + std::string(kRunFolderMarker) +
                  " or summary.json): refusing to mix a run with its files or to delete them");
  }
  for (const std::string& in : inputs) {
    if (!in.empty() && Inside(in, dir)) {
      Fail(dir, "holds a previous run and the input " + in + ": emptying it would delete the input "
                "(write the new run to another folder)");
    }
  }
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    fs::remove_all(e.path(), ec);
    if (ec) Fail(dir, "cannot remove the previous run's " + e.path().filename().string() + ": " + ec.message());
  }
  WriteMarker(dir, producer);
  return RunFolderState::kCleaned;
}

std::optional<int> PrepareRunFolderOption(const std::string& option, const std::string& dir,
                                          const std::string& producer, const std::vector<std::string>& inputs) {
  try {
    (void)PrepareRunFolder(dir, producer, inputs);
  } catch (const RunFolderError& e) {
    std::cerr << producer << ": " << option << " " << e.what() << '\n';
    return 2;
  }
  return std::nullopt;
}

}  // namespace fsvf::run
