// svf_verdict: the verdict of an SVF run from its two run folders (vehicle_sim's and flight_sw's):
// the two halves of the run record are read back, joined and judged by the same code as the FES.
// Writes DIR/summary.json and prints one line.
//   svf_verdict --mission M --vehicle-run out/svf/vehicle_sim --fsw-run out/svf/flight_sw --out out/svf
// Exit codes: 0 pass, 1 verdict fail, 2 bad input or usage, 3 invalid run (a facility fault).
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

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
  RunRecord r = fsvf::facility::NewRecord(m, v.kind, "svf_verdict");
  std::string why;
  // A process that saw its own loop stall is the cause: it is named first (the other side then
  // only saw the consequence, e.g. old commands).
  const bool f_first = !f.valid && f.invalid_reason.rfind("stalled", 0) == 0 &&
                       !(!v.valid && v.invalid_reason.rfind("stalled", 0) == 0);
  const std::string vs = v.valid ? "" : "vehicle_sim: " + v.invalid_reason;
  const std::string fs = f.valid ? "" : "flight_sw: " + f.invalid_reason;
  for (const std::string& x : f_first ? std::vector<std::string>{fs, vs} : std::vector<std::string>{vs, fs}) {
    if (!x.empty()) why += (why.empty() ? "" : "; ") + x;
  }
  if (v.kind != f.kind) {
    why += (why.empty() ? "" : "; ") + std::string("the processes ran in different modes (") +
           fsvf::run::RunKindLabel(v.kind) + ", " + fsvf::run::RunKindLabel(f.kind) + ")";
  }
  const bool streams_match = v.command_digest == f.command_digest;
  if (why.empty() && v.kind == fsvf::run::RunKind::kSvfLockstep && !streams_match) {
    why = "lockstep: the simulator applied another command stream than flight_sw sent";
  }
  r.valid = why.empty();
  r.invalid_reason = why;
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"svf_verdict: pass/fail of an SVF run from both processes' run folders"};
  std::string mission, vrun, frun, out;
  app.add_option("--mission", mission)->required();
  app.add_option("--vehicle-run", vrun)->required();
  app.add_option("--fsw-run", frun)->required();
  app.add_option("--out", out, "folder for the combined summary.json")->required()->check(fsvf::cli::WritableFolder());
  fsvf::OverrideOptions overrides(app);  // the same --set/--seed the two processes were given
  fsvf::AddVersionFlag(app, "svf_verdict");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  fsvf::facility::MissionFile m;
  RunRecord v, f;
  try {
    m = fsvf::facility::LoadMissionFile(mission, "", overrides.Overrides());
    v = fsvf::run::ReadSummary(vrun + "/summary.json");
    f = fsvf::run::ReadSummary(frun + "/summary.json");
  } catch (const std::exception& e) {
    std::cerr << "svf_verdict: " << e.what() << '\n';
    return 2;
  }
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
