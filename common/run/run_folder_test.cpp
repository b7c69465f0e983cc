#include "common/run/run_folder.hpp"

#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

namespace fs = std::filesystem;
using fsvf::run::PrepareRunFolder;
using fsvf::run::RunFolderError;
using fsvf::run::RunFolderState;

namespace {
fs::path Scratch(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("fsvf_run_folder_test_" + name);
  fs::remove_all(p);
  return p;
}
void Touch(const fs::path& p) { std::ofstream(p) << "x\n"; }
std::string ErrorOf(const std::string& dir) {
  try {
    (void)PrepareRunFolder(dir, "test");
  } catch (const RunFolderError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("A run folder is created, or used when empty, and marked", "[run][run_folder]") {
  const fs::path d = Scratch("new");
  CHECK(PrepareRunFolder((d / "a/b").string(), "fes") == RunFolderState::kCreated);
  CHECK(fs::is_regular_file(d / "a/b/.fsvf_run"));
  fs::create_directories(d / "empty");
  CHECK(PrepareRunFolder((d / "empty").string(), "fes") == RunFolderState::kEmpty);
  CHECK(fs::is_regular_file(d / "empty/.fsvf_run"));
  fs::remove_all(d);
}

TEST_CASE("A folder holding a previous run is emptied: no file of the old run survives", "[run][run_folder]") {
  const fs::path d = Scratch("old");
  REQUIRE(PrepareRunFolder(d.string(), "fes") == RunFolderState::kCreated);
  Touch(d / "flight_log.csv");  // the old run's files, one a folder
  fs::create_directories(d / "vehicle_sim");
  Touch(d / "vehicle_sim/log.csv");
  CHECK(PrepareRunFolder(d.string(), "fes") == RunFolderState::kCleaned);
  CHECK(!fs::exists(d / "flight_log.csv"));
  CHECK(!fs::exists(d / "vehicle_sim"));
  CHECK(fs::is_regular_file(d / ".fsvf_run"));
  // A run written before the marker existed is recognised by its summary.json.
  const fs::path legacy = Scratch("legacy");
  fs::create_directories(legacy);
  Touch(legacy / "summary.json");
  Touch(legacy / "log.csv");
  CHECK(PrepareRunFolder(legacy.string(), "fes") == RunFolderState::kCleaned);
  CHECK(!fs::exists(legacy / "log.csv"));
  fs::remove_all(d);
  fs::remove_all(legacy);
}

TEST_CASE("A folder of other files, a file and an uncreatable path are refused untouched", "[run][run_folder]") {
  const fs::path d = Scratch("foreign");
  fs::create_directories(d);
  Touch(d / "notes.txt");
  CHECK(ErrorOf(d.string()).find("is not empty and holds no run") != std::string::npos);
  CHECK(fs::exists(d / "notes.txt"));
  CHECK(!fs::exists(d / ".fsvf_run"));
  CHECK(ErrorOf((d / "notes.txt").string()) == (d / "notes.txt").string() + ": exists and is not a folder");
  CHECK(ErrorOf((d / "notes.txt/run").string()).find("cannot create the run folder") != std::string::npos);
  CHECK(ErrorOf("/proc/fsvf_run").find("/proc/fsvf_run: cannot create the run folder: ") == 0);
  fs::remove_all(d);
}

TEST_CASE("A previous run is not emptied while it holds an input of the new run", "[run][run_folder]") {
  const fs::path d = Scratch("input");
  REQUIRE(PrepareRunFolder(d.string(), "fes") == RunFolderState::kCreated);
  Touch(d / "config.resolved.yaml");
  std::string e;
  try {
    (void)PrepareRunFolder(d.string(), "fes", {(d / "config.resolved.yaml").string()});
  } catch (const RunFolderError& ex) {
    e = ex.what();
  }
  CHECK(e.find("emptying it would delete the input") != std::string::npos);
  CHECK(fs::exists(d / "config.resolved.yaml"));
  // An input elsewhere (a sibling folder sharing the name's prefix) does not stop the cleaning.
  fs::create_directories(d.string() + "_x");
  Touch(d.string() + "_x/m.yaml");
  CHECK(PrepareRunFolder(d.string(), "fes", {d.string() + "_x/m.yaml"}) == RunFolderState::kCleaned);
  fs::remove_all(d);
  fs::remove_all(d.string() + "_x");
}
