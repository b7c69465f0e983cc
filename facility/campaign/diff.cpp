#include "facility/campaign/diff.hpp"

#include <algorithm>
#include <fstream>
#include <map>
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
  return {{"rows_a", a.rows.size()},    {"rows_b", b.rows.size()}, {"matched", matched},
          {"only_a", only_a},           {"only_b", only_b},        {"changed", changed},
          {"status_changes", status_changes},
          {"identical", changed.empty() && only_a.empty() && only_b.empty()}};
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
