#include "facility/campaign/merge.hpp"

#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/config/config_node.hpp"
#include "facility/campaign/csv.hpp"
#include "facility/campaign/result.hpp"
#include "facility/campaign/stats.hpp"
#include "flight_sw/mvm/mode_selector.hpp"

namespace fsvf::campaign {
namespace {

void WriteAtomic(const std::string& path, const std::string& text) {
  // Per-process temporary name: shards sharing a folder re-plan it at the same time (campaign-parallel
  // shards lost the manifest to "cannot rename manifest.csv.tmp"); the last rename wins, same content.
  const std::string tmp = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(tmp + ": cannot write");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot rename");
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A JSON value as a CSV cell: null -> empty, numbers shortest round-trip, strings as they are.
std::string Cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_integer() || v.is_number_unsigned()) return v.dump();
  if (v.is_number()) return FormatShortest(v.get<double>());
  return v.dump();
}

std::string Xml(const std::string& s) {
  std::string o;
  for (const char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string Join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

std::vector<std::string> SplitSemi(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ';')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

// One runs.csv line: the fixed columns (RunsColumns) then the d.NAME values.
std::string RunsLine(const Scenario& s, const nlohmann::json& r, const std::string& fac,
                     const std::vector<std::string>& dnames) {
  const nlohmann::json& m = r["metrics"];
  auto metric = [&](const char* k) { return m.contains(k) ? m[k] : nlohmann::json(nullptr); };
  std::vector<std::string> f = {s.id, s.cls, s.variant, s.vehicle, std::to_string(s.index), std::to_string(s.seed),
                                r["status"].get<std::string>(), Cell(r["verdict"]), Cell(r["reason"]), s.expected};
  for (const char* k : {"landing_error_m", "touchdown_vz_mps", "tilt_deg", "rate_norm_dps", "fuel_used_kg",
                        "flight_time_s", "plans_applied", "solves", "iterations_median", "iterations_max",
                        "solve_ms_median", "solve_ms_mean", "solve_ms_max", "solve_ms_min", "replan_reasons",
                        "modes", "emergency", "min_error", "infeasibility", "command_digest"}) {
    f.push_back(Cell(metric(k)));
  }
  f.push_back(Cell(r["wall_s"]));
  f.push_back(fac);
  f.push_back(Join(s.requirements, ";"));
  f.push_back(s.factor);
  f.push_back(RerunCommand(s));
  f.push_back(Cell(metric("touchdown_r_east_m")));
  f.push_back(Cell(metric("touchdown_r_north_m")));
  f.push_back(FormatShortest(s.pad_east_m));
  f.push_back(FormatShortest(s.pad_north_m));
  for (const std::string& d : dnames) {
    const auto it = std::find_if(s.dispersed.begin(), s.dispersed.end(), [&](const auto& p) { return p.first == d; });
    f.push_back(it == s.dispersed.end() ? "" : FormatShortest(it->second));
  }
  for (const std::string& k : RunsTailColumns()) f.push_back(Cell(metric(k.c_str())));
  return CsvLine(f);
}

}  // namespace

const std::vector<std::string>& RunsColumns() {
  static const std::vector<std::string> k = {
      "id", "class", "variant", "vehicle", "index", "seed", "status", "verdict", "reason", "expected",
      "landing_error_m", "touchdown_vz_mps", "tilt_deg", "rate_norm_dps", "fuel_used_kg", "flight_time_s",
      "plans_applied", "solves", "iterations_median", "iterations_max", "solve_ms_median", "solve_ms_mean",
      "solve_ms_max", "solve_ms_min", "replan_reasons", "modes", "emergency", "min_error", "infeasibility",
      "command_digest", "wall_s", "facility", "requirements", "factor", "rerun", "touchdown_r_east_m",
      "touchdown_r_north_m", "pad_east_m", "pad_north_m"};
  return k;
}

const std::vector<std::string>& RunsTailColumns() {
  static const std::vector<std::string> k = {"fault_t_s",         "fault_h_m",        "fault_v_up_mps",
                                             "fault_twr",         "braking_bound_mps", "braking_soft_at_m"};
  return k;
}

std::vector<std::string> CriteriaOfFailure(const std::string& s) {
  auto starts = [&](const char* p) { return s.rfind(p, 0) == 0; };
  // Every sentence of the cannot_brake rule names it (declaration, certificate, safe action, handling).
  if (s.find("cannot_brake") != std::string::npos) return {"cannot_brake"};
  if (starts("no touchdown")) return {"landing_error", "touchdown_pad", "touchdown_vz", "tilt", "rate"};
  if (starts("touched down nearest pad")) return {"touchdown_pad"};
  if (starts("landing error")) return {"landing_error"};
  if (starts("touchdown vertical speed")) return {"touchdown_vz"};
  if (starts("tilt at touchdown")) return {"tilt"};
  if (starts("angular rate norm")) return {"rate"};
  if (s.find("plans applied") != std::string::npos || starts("no plan applied")) return {"plans"};
  return {"outcome"};  // expected/unexpected emergency, min-error, no takeoff, and anything new
}

void WriteCampaignMeta(const std::string& out_dir, const CampaignSpec& spec) {
  nlohmann::json j;
  j["campaign"] = spec.name;
  j["campaign_file"] = spec.path;
  j["campaign_seed"] = spec.seed;
  j["timeout_s"] = spec.timeout_s;
  j["requirements"] = nlohmann::json::array();
  for (const Requirement& r : spec.requirements) {
    j["requirements"].push_back({{"id", r.id}, {"criterion", r.criterion}, {"text", r.text}});
  }
  WriteAtomic(out_dir + "/campaign.json", j.dump(1) + "\n");
}

void WriteSelection(const std::string& out_dir, const std::vector<Scenario>& rows) {
  std::string text;
  for (const Scenario& s : rows) text += s.id + "\n";
  WriteAtomic(out_dir + "/selection.txt", text);
}

std::string CannotBrakeCoverageKey(const nlohmann::json& infeasibility,
                                   const nlohmann::json& braking_bound_mps) {
  const bool certified = braking_bound_mps.is_number() && braking_bound_mps.get<double>() > 0.6;
  if (infeasibility == "cannot_brake") return certified ? "declared_certified" : "declared_not_certified";
  // Another declaration (thrust_below_weight: below the weight) is no missing cannot_brake.
  if (certified && infeasibility.is_null()) return "certified_not_declared";
  return "";
}

namespace {

struct Group {
  int planned = 0, passed = 0, failed = 0, errored = 0;
};

/// The rows this folder's run selected (selection.txt), or the whole manifest.
std::vector<Scenario> SelectedRows(const std::string& dir, const std::vector<Scenario>& manifest) {
  if (!std::filesystem::exists(dir + "/selection.txt")) return manifest;
  std::set<std::string> sel;
  std::stringstream ss(ReadText(dir + "/selection.txt"));
  std::string id;
  while (std::getline(ss, id)) {
    if (!id.empty()) sel.insert(id);
  }
  std::vector<Scenario> rows;
  for (const Scenario& s : manifest) {
    if (sel.count(s.id)) rows.push_back(s);
  }
  return rows;
}

/// What the merge accumulates over the rows: the tables' text, the counts, the coverage, the
/// failures, the JUnit cases.
struct MergeTally {
  std::string runs_csv, solves_csv;
  int passed = 0, failed = 0, errored = 0;
  std::map<std::string, Group> groups;
  std::vector<std::string> group_order;
  std::map<std::string, Group> per_class;
  std::map<std::string, std::vector<double>> solve_ms, iterations;  // per facility
  std::map<std::string, int> mode_runs, transition_runs, reason_runs;
  std::map<std::string, Group> req;
  int emergency = 0, min_error = 0, infeasible = 0;
  int cannot_brake_certified = 0, cannot_brake_uncertified = 0, certified_undeclared = 0;
  nlohmann::json failures = nlohmann::json::array();
  std::map<std::string, std::set<std::string>> limits_of;  // class -> the limits its rows were judged against
  std::map<std::string, std::vector<std::string>> junit;  // class.variant -> testcases
  std::map<std::string, std::array<int, 3>> junit_counts;  // tests, failures, errors
  std::set<std::string> ids_seen;
  bool reconciled = true;
};

/// What the merge knows of the campaign while it reads the rows.
struct MergeContext {
  const std::string& dir;
  const std::string& facility_name;
  const std::vector<std::string>& dnames;
  const std::map<std::string, std::string>& criterion_of;  // requirement id -> criterion
};

/// The criterion a requirement is judged by ("" for an id the campaign does not list).
std::string CriterionOf(const MergeContext& cx, const std::string& requirement) {
  const auto it = cx.criterion_of.find(requirement);
  return it == cx.criterion_of.end() ? std::string() : it->second;
}

/// One row of the plan: its result (or an errored one) tallied.
void TallyRow(const MergeContext& cx, const Scenario& s, MergeTally& t) {
  const std::string& dir = cx.dir;
  const std::string& facility_name = cx.facility_name;
  if (!t.ids_seen.insert(s.id).second) t.reconciled = false;  // duplicate ids
  std::string err;
  const auto res = ReadResult(dir, s.id, err);
  nlohmann::json r = res ? *res
                         : ErroredResult(s, err.empty() ? "no result (never run, or the run was lost)" : err, 0.0,
                                         facility_name);
  const std::string status = r["status"];
  const nlohmann::json& m = r["metrics"];
  auto metric = [&](const char* k) { return m.contains(k) ? m[k] : nlohmann::json(nullptr); };
  if (status == "passed") ++t.passed;
  else if (status == "failed") ++t.failed;
  else ++t.errored;
  const std::string gkey = s.cls + "|" + s.variant + "|" + s.vehicle;
  if (!t.groups.count(gkey)) t.group_order.push_back(gkey);
  for (Group* g : {&t.groups[gkey], &t.per_class[s.cls], &t.per_class["overall"]}) {
    ++g->planned;
    if (status == "passed") ++g->passed;
    else if (status == "failed") ++g->failed;
    else ++g->errored;
  }
  const std::string fac = r.value("facility", facility_name);
  for (const auto& sv : r["solves"]) {
    t.solves_csv += CsvLine({s.id, fac, Cell(sv["index"]), Cell(sv["reason"]), Cell(sv["kind"]), Cell(sv["status"]),
                           Cell(sv["iterations"]), Cell(sv["solve_ms"])});
    t.solve_ms[fac].push_back(sv["solve_ms"].get<double>());
    t.iterations[fac].push_back(sv["iterations"].get<double>());
  }
  if (status != "errored") {
    // Counted once per run (a run that enters a mode twice exercised it once).
    std::set<std::string> modes_seen, transitions_seen, reasons_seen;
    for (const std::string& mode : SplitSemi(Cell(metric("modes")))) {
      if (modes_seen.insert(mode).second) ++t.mode_runs[mode];
    }
    for (const auto& tn : r["transitions"]) {
      const std::string name = tn.get<std::string>();
      if (transitions_seen.insert(name).second) ++t.transition_runs[name];
    }
    for (const std::string& why : SplitSemi(Cell(metric("replan_reasons")))) {
      if (reasons_seen.insert(why).second) ++t.reason_runs[why];
    }
    if (metric("emergency") == 1) ++t.emergency;
    if (metric("min_error") == 1) ++t.min_error;
    if (!metric("infeasibility").is_null()) ++t.infeasible;
    // cannot_brake declarations, with or without the truth's certificate; certified rows not declared.
    // (the test plan's soft speed: touchdown_vz 0.5 + tol 0.1; the verdict uses the row's own criteria)
    const std::string cb = CannotBrakeCoverageKey(metric("infeasibility"), metric("braking_bound_mps"));
    if (cb == "declared_certified") ++t.cannot_brake_certified;
    if (cb == "declared_not_certified") ++t.cannot_brake_uncertified;
    if (cb == "certified_not_declared") ++t.certified_undeclared;
  }
  // Requirements this row verifies: failed when one of the verdict's sentences breaks its criterion.
  std::set<std::string> broken;
  for (const auto& f : r["failures"]) {
    for (const std::string& c : CriteriaOfFailure(f.get<std::string>())) broken.insert(c);
  }
  for (const std::string& id : s.requirements) {
    Group& g = t.req[id];
    ++g.planned;
    if (status == "errored") ++g.errored;
    else if (broken.count(CriterionOf(cx, id))) ++g.failed;
    else ++g.passed;
  }
  if (r.contains("limits") && r["limits"].is_object() && !r["limits"].empty()) {
    t.limits_of[s.cls].insert(r["limits"].dump());
  }
  const std::string rerun = RerunCommand(s);
  if (status != "passed") {
    // What the report groups and links by: the row's class and variant, the criteria its verdict
    // broke (errored: the facility's), the command that makes its run folder and where that is.
    nlohmann::json crit = nlohmann::json::array();
    if (status == "errored") crit.push_back("errored");
    for (const std::string& c : broken) crit.push_back(c);
    if (status == "failed" && broken.empty()) crit.push_back("outcome");
    const bool folder = std::filesystem::exists(dir + "/runs/" + s.id + "/summary.json");
    t.failures.push_back({{"id", s.id}, {"status", status}, {"reason", r["reason"]}, {"rerun", rerun},
                        {"class", s.cls}, {"variant", s.variant}, {"vehicle", s.vehicle}, {"criteria", crit},
                        {"run_folder", folder ? nlohmann::json("runs/" + s.id) : nlohmann::json(nullptr)},
                        {"make_run_folder", "build/bin/campaign rerun " + s.id + " --out " + dir}});
  }
  t.runs_csv += RunsLine(s, r, fac, cx.dnames);

  const std::string suite = s.cls + "." + s.variant;

  std::string tc = "    <testcase name=\"" + Xml(s.id) + "\" classname=\"" + Xml(suite) + "\" time=\"" +
                   Cell(r["wall_s"]) + "\">";
  auto& jc = t.junit_counts[suite];
  ++jc[0];
  if (status == "failed") {
    ++jc[1];
    tc += "<failure message=\"" + Xml(Cell(r["reason"])) + "\">" + Xml(rerun) + "</failure>";
  } else if (status == "errored") {
    ++jc[2];
    tc += "<error message=\"" + Xml(Cell(r["reason"])) + "\">" + Xml(rerun) + "</error>";
  }
  t.junit[suite].push_back(tc + "</testcase>\n");
}

/// SVF lockstep rows (results/ID.svf-lockstep.json): extra runs.csv rows beside the FES's, compared
/// with them (verdict and command digest); they do not count in planned/passed (the FES is judged).
nlohmann::json TallySvfRows(const MergeContext& cx, const std::vector<Scenario>& manifest, MergeTally& t) {
  const std::string& dir = cx.dir;
  nlohmann::json svf = {{"rows", 0}, {"same", 0}, {"mismatches", nlohmann::json::array()}};
  for (const Scenario& s : manifest) {
    std::string err;
    const auto sv = ReadResult(dir, ResultKey(s.id, "svf-lockstep"), err);
    if (!sv) {
      if (!err.empty()) svf["mismatches"].push_back({{"id", s.id}, {"why", err}});
      continue;
    }
    svf["rows"] = svf["rows"].get<int>() + 1;
    for (const auto& x : (*sv)["solves"]) {
      t.solves_csv += CsvLine({s.id, "svf-lockstep", Cell(x["index"]), Cell(x["reason"]), Cell(x["kind"]),
                             Cell(x["status"]), Cell(x["iterations"]), Cell(x["solve_ms"])});
      t.solve_ms["svf-lockstep"].push_back(x["solve_ms"].get<double>());
      t.iterations["svf-lockstep"].push_back(x["iterations"].get<double>());
    }
    t.runs_csv += RunsLine(s, *sv, "svf-lockstep", cx.dnames);
    const auto fes = ReadResult(dir, s.id, err);
    auto digest = [](const nlohmann::json& r) { return r["metrics"].value("command_digest", std::string()); };
    const bool same = fes && (*fes)["verdict"] == (*sv)["verdict"] && !digest(*fes).empty() &&
                      digest(*fes) == digest(*sv) && (*sv)["status"] != "errored";
    if (same) {
      svf["same"] = svf["same"].get<int>() + 1;
    } else {
      svf["mismatches"].push_back(
          {{"id", s.id},
           {"why", !fes ? std::string("no FES result")
                        : "FES " + Cell((*fes)["verdict"]) + " " + digest(*fes) + ", SVF " + Cell((*sv)["verdict"]) +
                              " " + digest(*sv) + ((*sv)["status"] == "errored" ? " (" + Cell((*sv)["reason"]) + ")" : "")}});
    }
  }
  return svf;
}

/// Result files that belong to no row of the plan: the merge would not account for them.
bool NoStrayResults(const std::string& dir, const std::vector<Scenario>& manifest) {
  namespace fs = std::filesystem;
  bool reconciled = true;
  if (fs::exists(dir + "/results")) {
    std::set<std::string> all_ids;
    for (const Scenario& s : manifest) all_ids.insert(s.id);
    for (const auto& e : fs::directory_iterator(dir + "/results")) {
      const std::string name = e.path().filename().string();
      const std::string stem = e.path().stem().string();  // ID or ID.svf-lockstep
      if (e.path().extension() == ".json" && !all_ids.count(stem.substr(0, stem.find('.')))) reconciled = false;
      (void)name;
    }
  }
  return reconciled;
}

/// Which modes, transitions, replan reasons and landings the rows exercised, and which never.
nlohmann::json Coverage(const MergeTally& t) {
  nlohmann::json cov;
  cov["modes"] = t.mode_runs;
  cov["transitions"] = t.transition_runs;
  cov["replan_reasons"] = t.reason_runs;
  cov["emergency_landings"] = t.emergency;
  cov["min_error_landings"] = t.min_error;
  cov["declared_infeasible"] = t.infeasible;
  cov["cannot_brake"] = {{"declared_certified", t.cannot_brake_certified},
                         {"declared_not_certified", t.cannot_brake_uncertified},
                         {"certified_not_declared", t.certified_undeclared}};
  std::vector<std::string> never;
  for (int i = 0; i < mvm::kModeCount; ++i) {
    const std::string name = mvm::ModeName(mvm::ModeFromIndex(i));
    if (!t.mode_runs.count(name)) never.push_back("mode " + name);
  }
  std::set<std::string> table_transitions;
  for (const mvm::ModeRow& row : mvm::GetModeRows()) {
    if (row.entry.disposition == mvm::Disposition::kTransition && row.entry.next != row.mode) {
      table_transitions.insert(std::string(mvm::ModeName(row.mode)) + "->" + mvm::ModeName(row.entry.next));
    }
  }
  for (const std::string& tr : table_transitions) {
    if (!t.transition_runs.count(tr)) never.push_back("transition " + tr);
  }
  for (const char* why : {"first_plan", "phase_change", "tracking_error", "propulsion_fault", "retarget", "retry"}) {
    if (!t.reason_runs.count(why)) never.push_back(std::string("replan reason ") + why);
  }
  if (t.emergency == 0) never.push_back("emergency landing");
  if (t.min_error == 0) never.push_back("min-error landing");
  if (t.infeasible == 0) never.push_back("declared infeasibility");
  cov["never_exercised"] = never;
  return cov;
}

/// junit.xml: one testsuite per class.variant, one testcase per row.
std::string JunitXml(const std::string& campaign, int planned, const MergeTally& t) {
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"" + Xml(campaign) +
                    "\" tests=\"" + std::to_string(planned) + "\" failures=\"" + std::to_string(t.failed) +
                    "\" errors=\"" + std::to_string(t.errored) + "\">\n";
  for (const auto& [suite, cases] : t.junit) {
    const auto& jc = t.junit_counts.at(suite);
    xml += "  <testsuite name=\"" + Xml(suite) + "\" tests=\"" + std::to_string(jc[0]) + "\" failures=\"" +
           std::to_string(jc[1]) + "\" errors=\"" + std::to_string(jc[2]) + "\">\n";
    for (const std::string& c : cases) xml += c;
    xml += "  </testsuite>\n";
  }
  xml += "</testsuites>\n";

  return xml;
}

}  // namespace

nlohmann::json Merge(const std::string& dir) {
  namespace fs = std::filesystem;
  const std::vector<Scenario> manifest = ReadManifest(dir + "/manifest.csv");
  const nlohmann::json meta = nlohmann::json::parse(ReadText(dir + "/campaign.json"));
  nlohmann::json run_info = nlohmann::json::object();
  if (fs::exists(dir + "/run.json")) run_info = nlohmann::json::parse(ReadText(dir + "/run.json"));
  const std::vector<Scenario> rows = SelectedRows(dir, manifest);
  std::map<std::string, std::string> criterion_of;  // requirement id -> criterion
  for (const auto& r : meta["requirements"]) criterion_of[r["id"]] = r["criterion"];

  const std::vector<std::string> dnames = DispersedNames(rows);
  std::vector<std::string> header = RunsColumns();
  for (const std::string& d : dnames) header.push_back("d." + d);
  for (const std::string& k : RunsTailColumns()) header.push_back(k);
  MergeTally t;
  t.runs_csv = CsvLine(header);
  t.solves_csv = CsvLine({"id", "facility", "index", "reason", "kind", "status", "iterations", "solve_ms"});
  const std::string facility_name = run_info.value("facility", "fes");
  const MergeContext cx{dir, facility_name, dnames, criterion_of};
  for (const Scenario& s : rows) TallyRow(cx, s, t);
  const nlohmann::json svf = TallySvfRows(cx, manifest, t);
  const int planned = static_cast<int>(rows.size());
  const bool reconciled =
      t.reconciled && NoStrayResults(dir, manifest) && planned == t.passed + t.failed + t.errored;

  nlohmann::json summary;
  summary["campaign"] = meta["campaign"];
  summary["campaign_seed"] = meta["campaign_seed"];
  summary["facility"] = facility_name;
  summary["planned"] = planned;
  summary["passed"] = t.passed;
  summary["failed"] = t.failed;
  summary["errored"] = t.errored;
  summary["reconciled"] = reconciled;
  // Without run.json (results merged from elsewhere) or with no time measured these facts do not
  // exist: null, not 0.
  const auto number_or_null = [&](const char* key) -> nlohmann::json {
    const auto it = run_info.find(key);
    return it != run_info.end() && it->is_number() ? *it : nlohmann::json(nullptr);
  };
  summary["wall_time_s"] = number_or_null("wall_time_s");
  const nlohmann::json run_count = number_or_null("scenarios_run");
  summary["scenarios_per_s"] = summary["wall_time_s"].is_number() && summary["wall_time_s"].get<double>() > 0.0 &&
                                       run_count.is_number()
                                   ? nlohmann::json(run_count.get<double>() / summary["wall_time_s"].get<double>())
                                   : nlohmann::json(nullptr);
  summary["jobs"] = number_or_null("jobs");
  summary["git_revision"] = FSVF_GIT_REVISION;
  summary["groups"] = nlohmann::json::array();
  for (const std::string& g : t.group_order) {
    const std::string cls = g.substr(0, g.find('|'));
    const std::string rest = g.substr(g.find('|') + 1);
    const Group& x = t.groups[g];
    summary["groups"].push_back({{"class", cls}, {"variant", rest.substr(0, rest.find('|'))},
                                 {"vehicle", rest.substr(rest.find('|') + 1)}, {"planned", x.planned},
                                 {"passed", x.passed}, {"failed", x.failed}, {"errored", x.errored}});
  }
  // k failures of n judged rows (errored rows count as failures: no evidence the flight was right).
  nlohmann::json st = nlohmann::json::object();
  for (const char* cls : {"1D", "3D", "RTG", "overall"}) {
    const Group& x = t.per_class[cls];
    const int k = x.failed + x.errored;
    st[cls] = {{"n", x.planned}, {"passed", x.passed}, {"failed", x.failed}, {"errored", x.errored},
               {"cp_upper_95", x.planned > 0 ? nlohmann::json(ClopperPearsonUpper(k, x.planned)) : nlohmann::json(nullptr)}};
  }
  summary["statistics"] = st;
  nlohmann::json solver = nlohmann::json::object();
  for (const auto& [fac, v] : t.solve_ms) {
    const Stats a = Describe(v), b = Describe(t.iterations[fac]);
    solver[fac] = {{"solves", a.count},
                   {"solve_ms", {{"median", a.median}, {"mean", a.mean}, {"max", a.max}, {"min", a.min}}},
                   {"iterations", {{"median", b.median}, {"mean", b.mean}, {"max", b.max}, {"min", b.min}}}};
  }
  summary["solver"] = solver;
  summary["requirements"] = nlohmann::json::array();
  for (const auto& r : meta["requirements"]) {
    const Group& g = t.req[r["id"]];
    summary["requirements"].push_back({{"id", r["id"]}, {"text", r["text"]}, {"criterion", r["criterion"]},
                                       {"scenarios", g.planned}, {"passed", g.passed}, {"failed", g.failed},
                                       {"errored", g.errored}});
  }
  summary["coverage"] = Coverage(t);
  summary["failures"] = t.failures;
  // Per class, the pass criteria's limits when every row of the class was judged against the same
  // ones (the report draws them), else null.
  summary["limits"] = nlohmann::json::object();
  for (const auto& [cls, set] : t.limits_of) {
    summary["limits"][cls] = set.size() == 1 ? nlohmann::json::parse(*set.begin()) : nlohmann::json(nullptr);
  }
  if (svf["rows"].get<int>() > 0 || !svf["mismatches"].empty()) summary["svf_lockstep"] = svf;

  const std::string xml = JunitXml(meta["campaign"].get<std::string>(), planned, t);
  WriteAtomic(dir + "/runs.csv", t.runs_csv);
  WriteAtomic(dir + "/solves.csv", t.solves_csv);
  WriteAtomic(dir + "/junit.xml", xml);
  WriteAtomic(dir + "/summary.json", summary.dump(1) + "\n");
  return summary;
}

int MergeExitCode(const nlohmann::json& summary) {
  if (summary["errored"].get<int>() > 0 || !summary["reconciled"].get<bool>()) return 3;
  // The SVF in lockstep must fly every sampled row as the FES did (a facility fault otherwise).
  if (summary.contains("svf_lockstep") && !summary["svf_lockstep"]["mismatches"].empty()) return 3;
  return summary["failed"].get<int>() > 0 ? 1 : 0;
}

}  // namespace fsvf::campaign
