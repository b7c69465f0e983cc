// svf_verdict: the verdict of an SVF run from its two run folders (vehicle_sim's and flight_sw's):
// the two halves of the run record are read back, joined and judged by the same code as the FES.
// Writes DIR/summary.json and prints one line.
//   svf_verdict --mission M --vehicle-run out/svf/vehicle_sim --fsw-run out/svf/flight_sw --out out/svf
// Exit codes: 0 pass, 1 verdict fail, 2 bad input or usage, 3 invalid run (a facility fault).
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "common/cli/command_line.hpp"
#include "common/cli/config_overrides.hpp"
#include "common/cli/validators.hpp"
#include "common/run/run_record.hpp"
#include "facility/mission/mission_file.hpp"

namespace {

using fsvf::run::RunRecord;

/// Both processes' records joined: the simulator's facts from vehicle_sim, the flight software's
/// from flight_sw; invalid if either was, or if in lockstep they saw different command streams.
RunRecord Join(const fsvf::facility::MissionFile& m, const RunRecord& v, const RunRecord& f) {
  using fsvf::run::InvalidKind;
  RunRecord r = fsvf::facility::NewRecord(m, v.kind, "svf_verdict");
  std::string why;
  std::optional<InvalidKind> kind;
  // The cause is named first: a process that left no record (killed), then one whose own loop
  // stalled; the other side then only saw the consequence (silence, old commands).
  const auto rank = [](const RunRecord& x) {
    if (x.valid) return 3;
    if (x.invalid_kind == InvalidKind::kNoRecord) return 0;
    return x.invalid_kind == InvalidKind::kStalled ? 1 : 2;
  };
  const bool f_first = rank(f) < rank(v);
  const std::string vs = v.valid ? "" : "vehicle_sim: " + v.invalid_reason;
  const std::string fs = f.valid ? "" : "flight_sw: " + f.invalid_reason;
  for (const RunRecord* x : f_first ? std::vector<const RunRecord*>{&f, &v} : std::vector<const RunRecord*>{&v, &f}) {
    if (!x->valid && !kind) kind = x->invalid_kind;
  }
  for (const std::string& x : f_first ? std::vector<std::string>{fs, vs} : std::vector<std::string>{vs, fs}) {
    if (!x.empty()) why += (why.empty() ? "" : "; ") + x;
  }
  if (v.kind != f.kind && v.invalid_kind != InvalidKind::kNoRecord && f.invalid_kind != InvalidKind::kNoRecord) {
    why += (why.empty() ? "" : "; ") + std::string("the processes ran in different modes (") +
           fsvf::run::RunKindLabel(v.kind) + ", " + fsvf::run::RunKindLabel(f.kind) + ")";
    if (!kind) kind = InvalidKind::kModeMismatch;
  }
  const bool streams_match = v.command_digest == f.command_digest;
  if (why.empty() && v.kind == fsvf::run::RunKind::kSvfLockstep && !streams_match) {
    why = "lockstep: the simulator applied another command stream than flight_sw sent";
    kind = InvalidKind::kStreamMismatch;
  }
  r.run_id = v.run_id ? v.run_id : f.run_id;
  r.valid = why.empty();
  r.invalid_reason = why;
  if (!r.valid) r.invalid_kind = kind;
  r.sim = v.sim;
  r.fsw = f.fsw;
  r.command_digest = f.command_digest;
  r.commands = f.commands;
  r.sim_time_s = v.sim_time_s;
  r.wall_time_s = v.wall_time_s;
  r.realtime_factor = v.realtime_factor;
  r.details["command_streams_match"] = streams_match;
  r.details["vehicle_sim"] = fsvf::run::ToJson(v);
  r.details["flight_sw"] = fsvf::run::ToJson(f);
  return r;
}

/// One process's half of the record from its run folder. A folder without summary.json is a
/// process that ended without writing it (killed, crashed): an invalid run, not bad input. A folder
/// that does not exist, or a record another process wrote, is bad input (throws).
RunRecord ReadHalf(const std::string& dir, const std::string& option, const std::string& producer,
                   const fsvf::facility::MissionFile& m) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw std::runtime_error(option + " " + dir + ": no such run folder");
  const fs::path file = fs::path(dir) / "summary.json";
  if (!fs::exists(file)) {
    RunRecord r = fsvf::facility::NewRecord(m, fsvf::run::RunKind::kSvfRealtime, producer);
    r.valid = false;
    r.invalid_kind = fsvf::run::InvalidKind::kNoRecord;
    r.invalid_reason = "no run record: " + producer + " ended without writing " + file.string() +
                       " (killed or crashed during the run)";
    return r;
  }
  RunRecord r = fsvf::run::ReadSummary(file);
  if (r.producer != producer) {
    throw std::runtime_error(option + " " + dir + ": the record was written by " + r.producer + ", not " + producer);
  }
  return r;
}

/// Empty if the two halves belong to this mission and to one run, else why not. Each process's
/// digest of the mission and vehicle files and the overrides it was given must be the one of those
/// given here; the run ids (both derived from the one handshake) must be the same. A half without a
/// record, or without a run id (its handshake never agreed), cannot be compared and is not.
std::string WhyHalvesDiffer(const fsvf::facility::MissionFile& m, bool overridden, const RunRecord& v,
                            const RunRecord& f) {
  const std::string want = fsvf::facility::NewRecord(m, v.kind, "svf_verdict").provenance.config_digest;
  std::string differs;
  for (const auto& [who, x] : {std::pair{"vehicle_sim", &v}, std::pair{"flight_sw", &f}}) {
    if (x->invalid_kind == fsvf::run::InvalidKind::kNoRecord || x->provenance.config_digest == want) continue;
    differs += fmt::format("{}{} ran with config digest {}", differs.empty() ? "" : ", ", who,
                           x->provenance.config_digest);
  }
  if (!differs.empty()) {
    return fmt::format("config digest {}, with {}: {}: the run was made with another mission or vehicle file or "
                       "other overrides; give the ones it was run with",
                       want, overridden ? "the --set/--seed given" : "no overrides", differs);
  }
  if (v.run_id && f.run_id && *v.run_id != *f.run_id) {
    return fmt::format("the halves are of two runs: vehicle_sim's record has run id {}, flight_sw's {} (each "
                       "process records the id agreed in its handshake); give the two folders of one run",
                       *v.run_id, *f.run_id);
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"svf_verdict: pass/fail of an SVF run from both processes' run folders"};
  fsvf::ShowDefaults(app);
  std::string mission, vrun, frun, out;
  std::string vehicle;
  app.add_option("--mission", mission, "the mission file both processes flew (the same --set/--seed below)")->required();
  app.add_option("--vehicle", vehicle, "the vehicle file both processes were given with --vehicle, if any");
  app.add_option("--vehicle-run", vrun, "vehicle_sim's run folder")->required();
  app.add_option("--fsw-run", frun, "flight_sw's run folder")->required();
  app.add_option("--out", out, "folder for the combined summary.json")->required()->check(fsvf::cli::WritableFolder());
  fsvf::OverrideOptions overrides(app);  // the same --set/--seed the two processes were given
  fsvf::AddVersionFlag(app, "svf_verdict");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  fsvf::facility::MissionFile m;
  RunRecord v, f;
  try {
    m = fsvf::facility::LoadMissionFile(mission, vehicle, overrides.Overrides());
    v = ReadHalf(vrun, "--vehicle-run", "vehicle_sim", m);
    f = ReadHalf(frun, "--fsw-run", "flight_sw", m);
  } catch (const std::exception& e) {
    std::cerr << "svf_verdict: " << e.what() << '\n';
    return 2;
  }
  if (const std::string why = WhyHalvesDiffer(m, !overrides.Overrides().empty(), v, f); !why.empty()) {
    std::cerr << "svf_verdict: --mission " << mission << ": " << why << '\n';
    return 2;
  }
  // A half that left no record ran in the mode of the other one.
  if (v.invalid_kind == fsvf::run::InvalidKind::kNoRecord) v.kind = f.kind;
  if (f.invalid_kind == fsvf::run::InvalidKind::kNoRecord) f.kind = v.kind;
  RunRecord r = Join(m, v, f);
  if (r.sim && r.fsw) fsvf::facility::Judge(m.criteria, m.sim.mission.header.pads, r);
  try {
    fsvf::run::WriteSummary(out, r);
  } catch (const std::exception& e) {
    std::cerr << "svf_verdict: " << e.what() << '\n';
    return 3;
  }
  if (!r.valid) std::printf("invalid run: %s\n", r.invalid_reason.c_str());  // exit 3 below
  std::printf("%s\n", fsvf::facility::OneLineSummary(r).c_str());
  if (r.verdict) {
    for (const auto& x : r.verdict->failures) std::printf("  - %s\n", x.c_str());
  }
  return fsvf::run::ExitCode(r);
}
