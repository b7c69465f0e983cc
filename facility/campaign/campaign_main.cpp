// campaign: plans, runs (worker processes, in-process FES), merges, reruns and reports test campaigns.
//   campaign plan --campaign config/campaigns/test_plan.yaml --out out/campaign
//   campaign run --campaign config/campaigns/test_plan.yaml --out out/campaign --jobs 2 [--sample 200]
//   campaign merge --out out/campaign ; campaign rerun 3D-robust-single-0007 --out out/campaign
// Exit codes: 0 all passed, 1 some failed, 2 bad input or usage, 3 facility fault or errored rows.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "common/cli/command_line.hpp"
#include "common/cli/validators.hpp"
#include "common/config/config_node.hpp"
#include "common/run/run_folder.hpp"
#include "facility/campaign/campaign_spec.hpp"
#include "facility/campaign/diff.hpp"
#include "facility/campaign/merge.hpp"
#include "facility/campaign/plan.hpp"
#include "facility/campaign/result.hpp"
#include "facility/campaign/runner.hpp"

namespace fs = std::filesystem;
using namespace fsvf::campaign;

namespace {

std::vector<std::string> SplitComma(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

/// A file another shard planning into the same folder at the same moment may have there before its
/// manifest.csv: --out's writability probe, or a campaign file being written beside its final name
/// (NAME.tmp.PID). Not "other files".
bool IsConcurrentPlanFile(const std::string& name) {
  if (name.rfind(".fsvf_probe_", 0) == 0) return true;
  for (const char* f : {"manifest.csv", "campaign.json", "campaign.resolved.yaml"}) {
    const std::string prefix = std::string(f) + ".tmp.";
    if (name.rfind(prefix, 0) == 0 && name.size() > prefix.size() &&
        name.find_first_not_of("0123456789", prefix.size()) == std::string::npos) {
      return true;
    }
  }
  return false;
}

// Plans into DIR: manifest.csv, campaign.resolved.yaml (the campaign file as planned), campaign.json.
std::vector<Scenario> PlanInto(const std::string& campaign_file, const std::string& out, CampaignSpec& spec) {
  // A folder with other files and no campaign in it is refused (nothing there is overwritten); the
  // batch backends' own log folders may come first.
  if (fs::is_directory(out) && !fs::exists(out + "/manifest.csv")) {
    for (const auto& e : fs::directory_iterator(out)) {
      const std::string name = e.path().filename().string();
      if (name != "slurm" && name != "parallel" && !IsConcurrentPlanFile(name)) {
        throw fsvf::ConfigError("--out " + out + ": holds other files ('" + name +
                                "') and no campaign (manifest.csv): use an empty or a new folder");
      }
    }
  }
  spec = LoadCampaign(campaign_file);
  std::vector<Scenario> plan = Plan(spec);
  fs::create_directories(out);
  WriteManifest(out + "/manifest.csv", plan);
  WriteCampaignMeta(out, spec);
  std::ifstream in(campaign_file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  std::ofstream res(out + "/campaign.resolved.yaml", std::ios::binary);
  res << "# campaign.resolved.yaml: the campaign file as planned (paths relative to " << campaign_file << ")\n"
      << "# git_revision: " << FSVF_GIT_REVISION << "\n# rows: " << plan.size() << "\n"
      << ss.str();
  return plan;
}

void PrintCounts(const std::vector<Scenario>& plan) {
  std::map<std::string, int> per;
  for (const Scenario& s : plan) ++per[s.cls];
  std::printf("planned %zu scenarios:", plan.size());
  for (const auto& [c, n] : per) std::printf(" %s %d", c.c_str(), n);
  std::printf("\n");
}

nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) throw std::runtime_error(path + ": not JSON");
  return j;
}

/// The run folders (logs, summary.json, plots) of the failed rows that have none, at most `max`: the
/// report links every failure to its folder. Returns how many were made.
int MakeFailureFolders(const std::string& out, const nlohmann::json& summary, int max) {
  if (max <= 0 || !summary.contains("failures")) return 0;
  const std::vector<Scenario> plan = ReadManifest(out + "/manifest.csv");
  int made = 0;
  for (const auto& f : summary["failures"]) {
    if (made >= max) break;
    const std::string id = f["id"].get<std::string>();
    if (fs::exists(out + "/runs/" + id + "/summary.json")) continue;
    const auto it = std::find_if(plan.begin(), plan.end(), [&](const Scenario& x) { return x.id == id; });
    if (it == plan.end()) continue;
    RunOptions o;
    o.out_dir = out;
    fs::create_directories(out + "/runs");
    (void)FlyRow(*it, o, out + "/runs/" + id);
    std::printf("report: run folder of %s: %s/runs/%s\n", id.c_str(), out.c_str(), id.c_str());
    ++made;
  }
  return made;
}

/// The merge in one line (with the Clopper-Pearson bound, as the batch backends print it), then the
/// failures.
void PrintMerged(const nlohmann::json& summary) {
  const nlohmann::json& cp = summary["statistics"]["overall"]["cp_upper_95"];
  std::printf("merged: %d planned, %d passed, %d failed, %d errored%s; overall CP upper 95%% %s\n",
              summary["planned"].get<int>(), summary["passed"].get<int>(), summary["failed"].get<int>(),
              summary["errored"].get<int>(), summary["reconciled"].get<bool>() ? "" : " (NOT reconciled)",
              cp.is_null() ? "null" : fmt::format("{:.3g}", cp.get<double>()).c_str());
  for (const auto& f : summary["failures"]) {
    std::printf("  %s %s: %s\n", f["id"].get<std::string>().c_str(), f["status"].get<std::string>().c_str(),
                f["reason"].get<std::string>().c_str());
  }
}

/// campaign diff A B: prints what changed, optionally writes it as JSON; 0 identical, 1 different.
int RunDiff(const std::string& a, const std::string& b, const std::string& json_path) {
  nlohmann::json d;
  try {
    d = DiffRuns(ReadRunsTable(a), ReadRunsTable(b));
  } catch (const std::exception& e) {
    std::cerr << "campaign: diff: " << e.what() << '\n';
    return 2;
  }
  d["a"] = a;
  d["b"] = b;
  if (!json_path.empty()) std::ofstream(json_path) << d.dump(1) << "\n";
  std::printf("campaign diff: %s (%zu rows) vs %s (%zu rows): %d matched, %zu changed, %zu only in A, %zu only in B\n",
              a.c_str(), d["rows_a"].get<std::size_t>(), b.c_str(), d["rows_b"].get<std::size_t>(),
              d["matched"].get<int>(), d["changed"].size(), d["only_a"].size(), d["only_b"].size());
  if (d["status_changes"].empty() && !d["changed"].empty()) std::printf("  no row changed status\n");
  for (const auto& [change, n] : d["status_changes"].items()) std::printf("  status %s: %d rows\n", change.c_str(), n.get<int>());
  for (const auto& [col, x] : d["largest_fact_changes"].items()) {
    std::printf("  largest %s change: %+.4g (%.4g -> %.4g) in %s\n", col.c_str(), x["delta"].get<double>(),
                x["a"].get<double>(), x["b"].get<double>(), x["id"].get<std::string>().c_str());
  }
  int shown = 0;
  for (const auto& row : d["changed"]) {  // status changes first, then outcomes, then facts
    if (++shown > 20) {
      std::printf("  ... %zu more (--json FILE for all)\n", d["changed"].size() - 20);
      break;
    }
    std::printf("  %s\n", fsvf::campaign::DescribeChangedRow(row).substr(0, 400).c_str());
  }
  std::printf("%s (host timing and the rerun command's paths are not compared)\n",
              d["identical"].get<bool>() ? "identical" : "different");
  return d["identical"].get<bool>() ? 0 : 1;
}

/// Every option of every subcommand (CLI11 binds to these).
struct Args {
  std::string campaign_file, out, ids, shard, facility = "fes", rerun_id, rerun_to, baseline;
  int jobs = 2, sample = 0, sample_folders = 0, report_folders = 30;
  bool resume = false, no_failure_folders = false, failure_folders = false;
  std::vector<std::string> inject_crash, inject_hang;
  double timeout_s = 0;
  std::string diff_a, diff_b, diff_json;
};

/// A folder holds one selection: another one would silently change what "planned" counts. false:
/// the folder holds another (said on stderr).
bool SameSelection(const std::string& out, const std::vector<Scenario>& rows) {
  std::ifstream prev(out + "/selection.txt");
  std::vector<std::string> before;
  for (std::string line; std::getline(prev, line);) before.push_back(line);
  std::vector<std::string> now;
  now.reserve(rows.size());
  for (const Scenario& x : rows) now.push_back(x.id);
  if (before.empty() || before == now) return true;
  std::cerr << "campaign: run: " << out << " holds a run of another selection (" << before.size()
            << " rows; this one has " << now.size()
            << "): use another --out, or the same --sample/--ids to continue it (--resume)\n";
  return false;
}

/// campaign run: plan, select (--ids, --sample), shard, fly in worker processes, merge.
int RunCmd(const Args& a) {
  int shard_i = 0, shard_n = 1;
  if (!a.shard.empty()) {
    if (std::sscanf(a.shard.c_str(), "%d/%d", &shard_i, &shard_n) != 2 || shard_n < 1 || shard_i < 0 ||
        shard_i >= shard_n) {
      std::cerr << "campaign: --shard " << a.shard << ": expected i/N with 0 <= i < N\n";
      return 2;
    }
  }
  CampaignSpec spec;
  const std::vector<Scenario> plan = PlanInto(a.campaign_file, a.out, spec);
  std::vector<Scenario> rows = plan;
  if (!a.ids.empty()) {
    const std::vector<std::string> want = SplitComma(a.ids);
    rows.clear();
    for (const std::string& id : want) {
      const auto it = std::find_if(plan.begin(), plan.end(), [&](const Scenario& s) { return s.id == id; });
      if (it == plan.end()) {
        std::cerr << "campaign: --ids: no row " << id << " in " << a.campaign_file << "\n";
        return 2;
      }
      rows.push_back(*it);
    }
  }
  if (a.sample > 0) rows = StratifiedSample(rows, a.sample);
  const bool svf = a.facility == "svf-lockstep";
  // The SVF a.sample is judged beside the FES rows (the merge adds its rows to runs.csv, a.facility
  // svf-lockstep); it becomes the FES selection only when there is none yet.
  if (!svf && !SameSelection(a.out, rows)) return 2;
  if (!svf || !fs::exists(a.out + "/selection.txt")) WriteSelection(a.out, rows);
  const std::vector<Scenario> mine = Shard(rows, shard_i, shard_n);
  RunOptions o;
  o.out_dir = a.out;
  o.jobs = a.jobs;
  o.timeout_s = a.timeout_s > 0 ? a.timeout_s : spec.timeout_s;
  o.resume = a.resume;
  o.failure_folders = a.failure_folders && !a.no_failure_folders;
  o.sample_folders = a.sample_folders;
  o.facility = a.facility;
  o.progress_tty = isatty(STDERR_FILENO) != 0;
  o.inject_crash = a.inject_crash;
  o.inject_hang = a.inject_hang;
  const RunCounts c = RunRows(mine, o);
  std::printf("ran %d of %d rows (%d skipped by --resume): %d passed, %d failed, %d errored in %.1f s "
              "(%.2f rows/s, %d jobs)\n",
              c.total - c.skipped, c.total, c.skipped, c.passed, c.failed, c.errored, c.wall_s,
              c.wall_s > 0 ? (c.total - c.skipped) / c.wall_s : 0.0, a.jobs);
  nlohmann::json info = {{"facility", a.facility},   {"jobs", a.jobs},
                         {"wall_time_s", c.wall_s}, {"scenarios_run", c.total - c.skipped},
                         {"shard", a.shard.empty() ? "0/1" : a.shard}};
  std::ofstream(a.out + (svf ? "/run.svf-lockstep.json" : "/run.json")) << info.dump(1) << "\n";
  if (svf && !fs::exists(a.out + "/run.json")) {
    std::ofstream(a.out + "/run.json") << nlohmann::json{{"facility", "fes"}, {"jobs", a.jobs}, {"wall_time_s", 0.0},
                                                       {"scenarios_run", 0}, {"shard", "0/1"}}.dump(1) << "\n";
  }
  if (shard_n > 1) {  // the merge waits for every a.shard (a dependent job)
    return c.errored > 0 ? 3 : (c.failed > 0 ? 1 : 0);
  }
  const nlohmann::json summary = Merge(a.out);
  PrintMerged(summary);
  std::printf("-> %s/summary.json\n", a.out.c_str());
  return MergeExitCode(summary);
}

/// campaign rerun ID: the row again, into its run folder, its digest compared with the campaign's.
int RerunCmd(const Args& a) {
  const std::vector<Scenario> plan = ReadManifest(a.out + "/manifest.csv");
  const auto it = std::find_if(plan.begin(), plan.end(), [&](const Scenario& s) { return s.id == a.rerun_id; });
  if (it == plan.end()) {
    std::cerr << "campaign: rerun: no row " << a.rerun_id << " in " << a.out << "/manifest.csv\n";
    return 2;
  }
  std::string err;
  const auto before = ReadResult(a.out, a.rerun_id, err);
  RunOptions o;
  o.out_dir = a.out;
  o.failure_folders = false;
  const std::string dir = a.rerun_to.empty() ? a.out + "/runs/" + a.rerun_id : a.rerun_to;
  if (const auto code = fsvf::run::PrepareRunFolderOption("--to", dir, "campaign rerun", {})) return *code;
  const nlohmann::json r = FlyRow(*it, o, dir);
  const std::string digest = r["metrics"].value("command_digest", std::string("none"));
  std::printf("%s: %s, digest %s\nrun folder: %s (summary.json, log.csv, flight_log.csv, events.csv, "
              "trajectory.png, timeseries.png)\nthe same flight with fes: %s\n",
              a.rerun_id.c_str(), r["status"].get<std::string>().c_str(), digest.c_str(), dir.c_str(),
              RerunCommand(*it, dir).c_str());
  if (r["status"] == "errored") {
    std::printf("errored: %s\n", r["reason"].get<std::string>().c_str());
    return 3;
  }
  if (before && before->contains("metrics") && (*before)["metrics"].contains("command_digest")) {
    const std::string old = (*before)["metrics"]["command_digest"].get<std::string>();
    std::printf("campaign result digest %s: %s\n", old.c_str(), old == digest ? "bit-identical" : "DIFFERENT");
    if (old != digest) return 3;
  } else {
    std::printf("no earlier result to compare with%s\n", err.empty() ? "" : (" (" + err + ")").c_str());
  }
  return r["status"] == "passed" ? 0 : 1;
}

/// campaign report: merge if needed, the failures' run folders, the baseline's diff, the page.
int ReportCmd(const Args& a) {
  nlohmann::json summary = fs::exists(a.out + "/summary.json") ? ReadJsonFile(a.out + "/summary.json") : Merge(a.out);
  if (MakeFailureFolders(a.out, summary, a.report_folders) > 0) summary = Merge(a.out);  // links to the new folders
  if (!a.baseline.empty()) {
    const nlohmann::json d = DiffRuns(ReadRunsTable(a.baseline), ReadRunsTable(a.out));
    nlohmann::json j = d;
    j["a"] = a.baseline;
    j["b"] = a.out;
    std::ofstream(a.out + "/diff.json") << j.dump(1) << "\n";
  } else {
    fs::remove(a.out + "/diff.json");
  }
  const std::string script = std::string(FSVF_SOURCE_DIR) + "/scripts/campaign_report.py";
  if (!fs::exists(script)) {
    std::cerr << "campaign: report: " << script << " is absent (written by the report engineer)\n";
    return 3;
  }
  const std::string cmd = "/usr/bin/python3 " + ShellQuote(script) + " " + ShellQuote(a.out);
  const int rc = std::system(cmd.c_str());
  return rc == 0 ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"campaign: plan, run, merge, rerun and report test campaigns in the FES"};
  fsvf::ShowDefaults(app);
  app.require_subcommand(1);
  Args a;

  CLI::App* plan_cmd = app.add_subcommand("plan", "write DIR/manifest.csv from a campaign file");
  plan_cmd->add_option("--campaign", a.campaign_file, "campaign file (config/campaigns/*.yaml)")->required();
  plan_cmd->add_option("--out", a.out, "campaign folder")->required()->check(fsvf::cli::WritableFolder());

  CLI::App* run_cmd = app.add_subcommand("run", "plan if needed, fly the rows in worker processes, merge");
  run_cmd->add_option("--campaign", a.campaign_file, "campaign file")->required();
  run_cmd->add_option("--out", a.out, "campaign folder")->required()->check(fsvf::cli::WritableFolder());
  run_cmd->add_option("--jobs", a.jobs, "worker processes (default 2)")->check(CLI::Range(1, 256));
  run_cmd->add_option("--shard", a.shard, "i/N: run rows i, i+N, ... of the selection (0-based)");
  run_cmd->add_flag("--resume", a.resume, "skip rows that have a valid passed/failed result");
  run_cmd->add_option("--sample", a.sample, "a stratified sample of about N rows (every class x variant x vehicle)")
      ->check(CLI::Range(1, 1000000));
  run_cmd->add_option("--ids", a.ids, "only these rows (comma separated ids)");
  run_cmd->add_option("--facility", a.facility, "fes, or svf-lockstep: the two SVF processes in lockstep (with --sample; FES rows flown beside)")
      ->check(CLI::IsMember({"fes", "svf-lockstep"}));
  run_cmd->add_option("--timeout-s", a.timeout_s, "per-scenario wall-clock limit (default: the campaign's timeout_s)")
      ->check(fsvf::cli::Positive());
  run_cmd->add_option("--sample-folders", a.sample_folders, "also write run folders for about N passed rows")
      ->check(fsvf::cli::IntRange(0, 1000000));
  run_cmd->add_flag("--failure-folders", a.failure_folders,
                    "fly failed rows a second time into DIR/runs/ID (logs, summary.json; same digest)");
  run_cmd->add_flag("--no-failure-folders", a.no_failure_folders, "the default (kept for old scripts)");
  run_cmd->add_option("--inject-crash", a.inject_crash, "test hook: the worker crashes (SIGSEGV) on this row")
      ->group("");
  run_cmd->add_option("--inject-hang", a.inject_hang, "test hook: the worker hangs on this row")->group("");

  CLI::App* merge_cmd = app.add_subcommand("merge", "results/*.json -> runs.csv, solves.csv, summary.json, junit.xml");
  merge_cmd->add_option("--out", a.out, "campaign folder (planned)")->required()->check(CLI::ExistingDirectory);

  CLI::App* rerun_cmd = app.add_subcommand(
      "rerun", "fly one row again into its run folder (logs, summary.json, plots) and compare its command digest");
  rerun_cmd->add_option("id", a.rerun_id, "row id")->required();
  rerun_cmd->add_option("--out", a.out, "campaign folder (planned)")->required()->check(CLI::ExistingDirectory);
  rerun_cmd->add_option("--to", a.rerun_to, "the run folder (default: CAMPAIGN/runs/ID, where the report links)")
      ->check(fsvf::cli::WritableFolder());

  CLI::App* diff_cmd = app.add_subcommand(
      "diff", "rows of two merged campaign folders whose verdict, digest, reason or key facts differ (exit 1)");
  diff_cmd->add_option("a", a.diff_a, "campaign folder A (merged)")->required()->check(CLI::ExistingDirectory);
  diff_cmd->add_option("b", a.diff_b, "campaign folder B (merged)")->required()->check(CLI::ExistingDirectory);
  diff_cmd->add_option("--json", a.diff_json, "also write the differences as JSON to FILE")
      ->check(fsvf::cli::WritableFile());

  CLI::App* report_cmd = app.add_subcommand(
      "report", "merge if needed, make the failed rows' run folders, then scripts/campaign_report.py DIR");
  report_cmd->add_option("--out", a.out, "campaign folder (planned)")->required()->check(CLI::ExistingDirectory);
  report_cmd->add_option("--baseline", a.baseline, "another campaign folder: the report shows what changed against it")
      ->check(CLI::ExistingDirectory);
  report_cmd->add_option("--failure-folders", a.report_folders,
                         "make the run folders (logs, plots) of at most this many failed rows that have none")
      ->check(fsvf::cli::IntRange(0, 100000));
  fsvf::AddVersionFlag(app, "campaign");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;

  try {
    if (*plan_cmd) {
      CampaignSpec spec;
      const std::vector<Scenario> plan = PlanInto(a.campaign_file, a.out, spec);
      PrintCounts(plan);
      std::printf("manifest: %s/manifest.csv\n", a.out.c_str());
      return 0;
    }
    if (*run_cmd) return RunCmd(a);
    if (*merge_cmd) {
      const nlohmann::json summary = Merge(a.out);
      PrintMerged(summary);
      return MergeExitCode(summary);
    }
    if (*rerun_cmd) return RerunCmd(a);
    if (*diff_cmd) return RunDiff(a.diff_a, a.diff_b, a.diff_json);
    if (*report_cmd) return ReportCmd(a);
  } catch (const fsvf::ConfigError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "campaign: " << e.what() << '\n';
    return 3;
  }
  return 2;
}
