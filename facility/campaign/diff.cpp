#include "facility/campaign/diff.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "facility/campaign/csv.hpp"

namespace fsvf::campaign {

bool IgnoredInDiff(const std::string& column) {
  return column == "wall_s" || column.rfind("solve_ms_", 0) == 0 || column == "rerun";
}

namespace {

using Row = std::map<std::string, std::string>;

std::map<std::pair<std::string, std::string>, Row> Index(const RunsTable& t, const char* which) {
  for (const char* c : {"id", "facility", "status"}) {
    if (std::find(t.header.begin(), t.header.end(), c) == t.header.end()) {
      throw std::runtime_error(std::string("runs.csv of ") + which + ": no '" + c + "' column");
    }
  }
  std::map<std::pair<std::string, std::string>, Row> out;
  for (const auto& r : t.rows) {
    Row row;
    for (std::size_t i = 0; i < t.header.size() && i < r.size(); ++i) row[t.header[i]] = r[i];
    out[{row["id"], row["facility"]}] = std::move(row);
  }
  return out;
}

}  // namespace

nlohmann::json DiffRuns(const RunsTable& a, const RunsTable& b) {
  const auto ia = Index(a, "A");
  const auto ib = Index(b, "B");
  nlohmann::json only_a = nlohmann::json::array(), only_b = nlohmann::json::array(), changed = nlohmann::json::array();
  std::map<std::string, int> status_changes;
  int matched = 0;
  std::vector<std::string> columns;  // either table's, in A's order then B's new ones
  for (const auto* h : {&a.header, &b.header}) {
    for (const std::string& c : *h) {
      if (!IgnoredInDiff(c) && std::find(columns.begin(), columns.end(), c) == columns.end()) columns.push_back(c);
    }
  }
  for (const auto& [key, ra] : ia) {
    const auto it = ib.find(key);
    if (it == ib.end()) {
      only_a.push_back(key.first);
      continue;
    }
    ++matched;
    const Row& rb = it->second;
    nlohmann::json changes = nlohmann::json::object();
    for (const std::string& c : columns) {
      const auto va = ra.find(c), vb = rb.find(c);
      const std::string sa = va == ra.end() ? "" : va->second, sb = vb == rb.end() ? "" : vb->second;
      if (sa != sb) changes[c] = {sa, sb};
    }
    if (changes.contains("status")) ++status_changes[ra.at("status") + "->" + rb.at("status")];
    if (!changes.empty()) changed.push_back({{"id", key.first}, {"facility", key.second}, {"changes", changes}});
  }
  for (const auto& [key, rb] : ib) {
    if (ia.find(key) == ia.end()) only_b.push_back(key.first);
  }
  changed = RowsByImportance(changed);
  return {{"rows_a", a.rows.size()},    {"rows_b", b.rows.size()}, {"matched", matched},
          {"only_a", only_a},           {"only_b", only_b},        {"changed", changed},
          {"status_changes", status_changes}, {"largest_fact_changes", LargestFactChanges(changed)},
          {"identical", changed.empty() && only_a.empty() && only_b.empty()}};
}

namespace {
// In the order a changed row tells them.
constexpr const char* kOutcomeColumns[] = {"status",        "verdict", "reason",        "emergency",
                                           "infeasibility", "min_error", "replan_reasons", "modes"};
}  // namespace

DiffColumnKind KindOfColumn(const std::string& column) {
  static const std::set<std::string> kOutcome(std::begin(kOutcomeColumns), std::end(kOutcomeColumns));
  static const std::set<std::string> kScenario = {"seed",    "class",    "variant",    "vehicle",     "index",
                                                  "expected", "requirements", "factor", "pad_east_m", "pad_north_m"};
  if (kOutcome.count(column) != 0) return DiffColumnKind::kOutcome;
  if (column == "command_digest") return DiffColumnKind::kDigest;
  if (kScenario.count(column) != 0 || column.rfind("d.", 0) == 0) return DiffColumnKind::kScenario;
  return DiffColumnKind::kFact;
}

std::string DescribeChangedRow(const nlohmann::json& row) {
  const auto text = [](const nlohmann::json& v) {
    const std::string s = v.get<std::string>();
    return s.empty() ? std::string("null") : s;
  };
  std::string out = row["id"].get<std::string>() + " (" + row["facility"].get<std::string>() + "):";
  int scenario = 0;
  bool first = true;
  const nlohmann::json& ch = row["changes"];
  for (const char* col : kOutcomeColumns) {
    if (!ch.contains(col)) continue;
    out += (first ? " " : "; ") + std::string(col) + " " + text(ch[col][0]) + " -> " + text(ch[col][1]);
    first = false;
  }
  for (const DiffColumnKind k : {DiffColumnKind::kFact, DiffColumnKind::kDigest}) {
    for (const auto& [col, v] : ch.items()) {
      if (KindOfColumn(col) != k) continue;
      out += (first ? " " : "; ") + col + " " + text(v[0]) + " -> " + text(v[1]);
      first = false;
    }
  }
  for (const auto& [col, v] : ch.items()) scenario += KindOfColumn(col) == DiffColumnKind::kScenario ? 1 : 0;
  if (scenario > 0) out += (first ? " " : "; ") + std::to_string(scenario) + " scenario columns";
  return out;
}

nlohmann::json RowsByImportance(const nlohmann::json& changed) {
  const auto rank = [](const nlohmann::json& row) {
    const nlohmann::json& ch = row["changes"];
    if (ch.contains("status")) return 0;
    int best = 4;
    for (const auto& [col, v] : ch.items()) {
      const DiffColumnKind k = KindOfColumn(col);
      best = std::min(best, k == DiffColumnKind::kOutcome ? 1 : k == DiffColumnKind::kFact ? 2 : 3);
    }
    return best;
  };
  std::vector<nlohmann::json> rows(changed.begin(), changed.end());
  std::stable_sort(rows.begin(), rows.end(), [&](const nlohmann::json& x, const nlohmann::json& y) {
    const int rx = rank(x), ry = rank(y);
    return rx != ry ? rx < ry : x["id"].get<std::string>() < y["id"].get<std::string>();
  });
  return rows;
}

nlohmann::json LargestFactChanges(const nlohmann::json& changed) {
  nlohmann::json out = nlohmann::json::object();
  for (const char* col : {"landing_error_m", "touchdown_vz_mps", "tilt_deg", "rate_norm_dps", "fuel_used_kg"}) {
    for (const auto& row : changed) {
      const auto it = row["changes"].find(col);
      if (it == row["changes"].end()) continue;
      const std::string sa = (*it)[0].get<std::string>(), sb = (*it)[1].get<std::string>();
      if (sa.empty() || sb.empty()) continue;
      double a = 0, b = 0;
      try {
        a = std::stod(sa);
        b = std::stod(sb);
      } catch (const std::exception&) {
        continue;  // not a number: no delta
      }
      if (!out.contains(col) || std::abs(b - a) > std::abs(out[col]["delta"].get<double>())) {
        out[col] = {{"id", row["id"]}, {"a", a}, {"b", b}, {"delta", b - a}};
      }
    }
  }
  return out;
}

RunsTable ReadRunsTable(const std::string& campaign_dir) {
  const std::string path = campaign_dir + "/runs.csv";
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open (is the campaign merged? campaign merge --out " + campaign_dir + ")");
  std::stringstream ss;
  ss << in.rdbuf();
  std::vector<std::vector<std::string>> rows = ParseCsv(ss.str(), path);
  if (rows.empty()) throw std::runtime_error(path + ": empty (no header)");
  RunsTable t;
  t.header = rows.front();
  t.rows.assign(rows.begin() + 1, rows.end());
  return t;
}

}  // namespace fsvf::campaign
