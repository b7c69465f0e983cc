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

#include "common/cli/command_line.hpp"
#include "common/cli/validators.hpp"
#include "common/config/config_node.hpp"
#include "facility/campaign/campaign_spec.hpp"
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

// Plans into DIR: manifest.csv, campaign.resolved.yaml (the campaign file as planned), campaign.json.
std::vector<Scenario> PlanInto(const std::string& campaign_file, const std::string& out, CampaignSpec& spec) {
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"campaign: plan, run, merge, rerun and report test campaigns in the FES"};
  fsvf::ShowDefaults(app);
  app.require_subcommand(1);
  std::string campaign_file, out, ids, shard, facility = "fes", rerun_id;
  int jobs = 2, sample = 0, sample_folders = 0;
  bool resume = false, no_failure_folders = false, failure_folders = false;
  std::vector<std::string> inject_crash, inject_hang;
  double timeout_s = 0;

  CLI::App* plan_cmd = app.add_subcommand("plan", "write DIR/manifest.csv from a campaign file");
  plan_cmd->add_option("--campaign", campaign_file, "campaign file (config/campaigns/*.yaml)")->required();
  plan_cmd->add_option("--out", out, "campaign folder")->required()->check(fsvf::cli::WritableFolder());

  CLI::App* run_cmd = app.add_subcommand("run", "plan if needed, fly the rows in worker processes, merge");
  run_cmd->add_option("--campaign", campaign_file, "campaign file")->required();
  run_cmd->add_option("--out", out, "campaign folder")->required()->check(fsvf::cli::WritableFolder());
  run_cmd->add_option("--jobs", jobs, "worker processes (default 2)")->check(CLI::Range(1, 256));
  run_cmd->add_option("--shard", shard, "i/N: run rows i, i+N, ... of the selection (0-based)");
  run_cmd->add_flag("--resume", resume, "skip rows that have a valid passed/failed result");
  run_cmd->add_option("--sample", sample, "a stratified sample of about N rows (every class x variant x vehicle)")
      ->check(CLI::Range(1, 1000000));
  run_cmd->add_option("--ids", ids, "only these rows (comma separated ids)");
  run_cmd->add_option("--facility", facility, "fes, or svf-lockstep: the two SVF processes in lockstep (with --sample; FES rows flown beside)")
      ->check(CLI::IsMember({"fes", "svf-lockstep"}));
  run_cmd->add_option("--timeout-s", timeout_s, "per-scenario wall-clock limit (default: the campaign's timeout_s)")
      ->check(fsvf::cli::Positive());
  run_cmd->add_option("--sample-folders", sample_folders, "also write run folders for about N passed rows")
      ->check(fsvf::cli::IntRange(0, 1000000));
  run_cmd->add_flag("--failure-folders", failure_folders,
                    "fly failed rows a second time into DIR/runs/ID (logs, summary.json; same digest)");
  run_cmd->add_flag("--no-failure-folders", no_failure_folders, "the default (kept for old scripts)");
  run_cmd->add_option("--inject-crash", inject_crash, "test hook: the worker crashes (SIGSEGV) on this row")
      ->group("");
  run_cmd->add_option("--inject-hang", inject_hang, "test hook: the worker hangs on this row")->group("");

  CLI::App* merge_cmd = app.add_subcommand("merge", "results/*.json -> runs.csv, solves.csv, summary.json, junit.xml");
  merge_cmd->add_option("--out", out, "campaign folder (planned)")->required()->check(CLI::ExistingDirectory);

  CLI::App* rerun_cmd = app.add_subcommand("rerun", "fly one row again and compare its command digest");
  rerun_cmd->add_option("id", rerun_id, "row id")->required();
  rerun_cmd->add_option("--out", out, "campaign folder (planned)")->required()->check(CLI::ExistingDirectory);

  CLI::App* report_cmd = app.add_subcommand("report", "merge if needed, then scripts/campaign_report.py DIR");
  report_cmd->add_option("--out", out, "campaign folder (planned)")->required()->check(CLI::ExistingDirectory);
  fsvf::AddVersionFlag(app, "campaign");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;

  try {
    if (*plan_cmd) {
      CampaignSpec spec;
      const std::vector<Scenario> plan = PlanInto(campaign_file, out, spec);
      PrintCounts(plan);
      std::printf("manifest: %s/manifest.csv\n", out.c_str());
      return 0;
    }
    if (*run_cmd) {
      int shard_i = 0, shard_n = 1;
      if (!shard.empty()) {
        if (std::sscanf(shard.c_str(), "%d/%d", &shard_i, &shard_n) != 2 || shard_n < 1 || shard_i < 0 ||
            shard_i >= shard_n) {
          std::cerr << "campaign: --shard " << shard << ": expected i/N with 0 <= i < N\n";
          return 2;
        }
      }
      CampaignSpec spec;
      const std::vector<Scenario> plan = PlanInto(campaign_file, out, spec);
      std::vector<Scenario> rows = plan;
      if (!ids.empty()) {
        const std::vector<std::string> want = SplitComma(ids);
        rows.clear();
        for (const std::string& id : want) {
          const auto it = std::find_if(plan.begin(), plan.end(), [&](const Scenario& s) { return s.id == id; });
          if (it == plan.end()) {
            std::cerr << "campaign: --ids: no row " << id << " in " << campaign_file << "\n";
            return 2;
          }
          rows.push_back(*it);
        }
      }
      if (sample > 0) rows = StratifiedSample(rows, sample);
      const bool svf = facility == "svf-lockstep";
      // The SVF sample is judged beside the FES rows (the merge adds its rows to runs.csv, facility
      // svf-lockstep); it becomes the FES selection only when there is none yet.
      if (!svf || !fs::exists(out + "/selection.txt")) WriteSelection(out, rows);
      const std::vector<Scenario> mine = Shard(rows, shard_i, shard_n);
      RunOptions o;
      o.out_dir = out;
      o.jobs = jobs;
      o.timeout_s = timeout_s > 0 ? timeout_s : spec.timeout_s;
      o.resume = resume;
      o.failure_folders = failure_folders && !no_failure_folders;
      o.sample_folders = sample_folders;
      o.facility = facility;
      o.progress_tty = isatty(STDERR_FILENO) != 0;
      o.inject_crash = inject_crash;
      o.inject_hang = inject_hang;
      const RunCounts c = RunRows(mine, o);
      std::printf("ran %d of %d rows (%d skipped by --resume): %d passed, %d failed, %d errored in %.1f s "
                  "(%.2f rows/s, %d jobs)\n",
                  c.total - c.skipped, c.total, c.skipped, c.passed, c.failed, c.errored, c.wall_s,
                  c.wall_s > 0 ? (c.total - c.skipped) / c.wall_s : 0.0, jobs);
      nlohmann::json info = {{"facility", facility},   {"jobs", jobs},
                             {"wall_time_s", c.wall_s}, {"scenarios_run", c.total - c.skipped},
                             {"shard", shard.empty() ? "0/1" : shard}};
      std::ofstream(out + (svf ? "/run.svf-lockstep.json" : "/run.json")) << info.dump(1) << "\n";
      if (svf && !fs::exists(out + "/run.json")) {
        std::ofstream(out + "/run.json") << nlohmann::json{{"facility", "fes"}, {"jobs", jobs}, {"wall_time_s", 0.0},
                                                           {"scenarios_run", 0}, {"shard", "0/1"}}.dump(1) << "\n";
      }
      if (shard_n > 1) {  // the merge waits for every shard (a dependent job)
        return c.errored > 0 ? 3 : (c.failed > 0 ? 1 : 0);
      }
      const nlohmann::json summary = Merge(out);
      std::printf("merged: %d planned, %d passed, %d failed, %d errored%s -> %s/summary.json\n",
                  summary["planned"].get<int>(), summary["passed"].get<int>(), summary["failed"].get<int>(),
                  summary["errored"].get<int>(), summary["reconciled"].get<bool>() ? "" : " (NOT reconciled)",
                  out.c_str());
      return MergeExitCode(summary);
    }
    if (*merge_cmd) {
      const nlohmann::json summary = Merge(out);
      std::printf("merged: %d planned, %d passed, %d failed, %d errored%s; overall CP upper 95%% %.3g\n",
                  summary["planned"].get<int>(), summary["passed"].get<int>(), summary["failed"].get<int>(),
                  summary["errored"].get<int>(), summary["reconciled"].get<bool>() ? "" : " (NOT reconciled)",
                  summary["statistics"]["overall"]["cp_upper_95"].is_null()
                      ? 1.0
                      : summary["statistics"]["overall"]["cp_upper_95"].get<double>());
      for (const auto& f : summary["failures"]) {
        std::printf("  %s %s: %s\n", f["id"].get<std::string>().c_str(), f["status"].get<std::string>().c_str(),
                    f["reason"].get<std::string>().c_str());
      }
      return MergeExitCode(summary);
    }
    if (*rerun_cmd) {
      const std::vector<Scenario> plan = ReadManifest(out + "/manifest.csv");
      const auto it = std::find_if(plan.begin(), plan.end(), [&](const Scenario& s) { return s.id == rerun_id; });
      if (it == plan.end()) {
        std::cerr << "campaign: rerun: no row " << rerun_id << " in " << out << "/manifest.csv\n";
        return 2;
      }
      std::string err;
      const auto before = ReadResult(out, rerun_id, err);
      RunOptions o;
      o.out_dir = out;
      o.failure_folders = false;
      const nlohmann::json r = FlyRow(*it, o);
      const std::string digest = r["metrics"].value("command_digest", std::string("none"));
      std::printf("%s: %s, digest %s\nrerun alone: %s\n", rerun_id.c_str(), r["status"].get<std::string>().c_str(),
                  digest.c_str(), RerunCommand(*it).c_str());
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
    if (*report_cmd) {
      if (!fs::exists(out + "/summary.json")) (void)Merge(out);
      const std::string script = std::string(FSVF_SOURCE_DIR) + "/scripts/campaign_report.py";
      if (!fs::exists(script)) {
        std::cerr << "campaign: report: " << script << " is absent (written by the report engineer)\n";
        return 3;
      }
      const std::string cmd = "/usr/bin/python3 " + ShellQuote(script) + " " + ShellQuote(out);
      const int rc = std::system(cmd.c_str());
      return rc == 0 ? 0 : 3;
    }
  } catch (const fsvf::ConfigError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "campaign: " << e.what() << '\n';
    return 3;
  }
  return 2;
}
