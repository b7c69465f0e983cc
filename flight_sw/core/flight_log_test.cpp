#include "flight_sw/core/flight_log.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <sstream>

using namespace fsvf;
using namespace fsvf::fsw;

namespace {
std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}
}  // namespace

TEST_CASE("Flight log CSV: time first, every column 'name {unit}', one value per column",
          "[flight_log]") {
  const std::vector<std::string> cols = Split(CsvHeader());
  REQUIRE(cols.size() > 40);
  CHECK(cols.front() == "t {s}");
  // "name {unit}": lower-case name, one space, a non-empty unit in braces (no std::regex: GCC 12
  // warns inside <regex> under the sanitizer builds).
  for (const std::string& c : cols) {
    INFO(c);
    const auto sp = c.find(' ');
    REQUIRE(sp != std::string::npos);
    const std::string name = c.substr(0, sp);
    const std::string unit = c.substr(sp + 1);
    CHECK_FALSE(name.empty());
    CHECK(std::all_of(name.begin(), name.end(),
                      [](char ch) { return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_'; }));
    REQUIRE(unit.size() >= 3);
    CHECK(unit.front() == '{');
    CHECK(unit.back() == '}');
    CHECK(unit.find_first_of("{}", 1) == unit.size() - 1);
  }

  FlightLogRow r;
  r.t_ns = 12'340'000'000;
  r.step = 1234;
  r.mode = 2;
  r.r_I_m = Vec3(100.5, -50.25, 25.125);
  r.tilt_rad = 10.0 * kDegToRad;
  r.err_r_I_m = Vec3(3, 4, 0);
  r.solver_event = SolverEvent::kApplied;
  std::string line;
  AppendCsvRow(r, line);
  REQUIRE(line.back() == '\n');
  line.pop_back();
  const std::vector<std::string> v = Split(line);
  REQUIRE(v.size() == cols.size());
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (cols[i] == name) return std::stod(v[i]);
    }
    FAIL("no column " << name);
    return 0.0;
  };
  CHECK(col("t {s}") == 12.34);
  CHECK(col("step {-}") == 1234);
  CHECK(col("mode {-}") == 2);
  CHECK(col("r_east {m}") == -50.25);
  CHECK(col("tilt {deg}") == Approx(10.0));
  CHECK(col("err_r {m}") == 5.0);
  CHECK(col("solver_event {-}") == 2);
}

TEST_CASE("Flight log CSV writer streams the header then one line per row", "[flight_log]") {
  std::ostringstream os;
  {
    CsvLogWriter w(os);
    FlightLogRow r;
    for (int i = 0; i < 3; ++i) {
      r.t_ns = i * 10'000'000;
      w.Write(r);
    }
  }
  std::istringstream is(os.str());
  std::string line;
  std::getline(is, line);
  CHECK(line == CsvHeader());
  int n = 0;
  while (std::getline(is, line)) {
    CHECK(Split(line).size() == Split(CsvHeader()).size());
    ++n;
  }
  CHECK(n == 3);
}

TEST_CASE("Event CSV has the same column count as its header", "[flight_log]") {
  MvmEvent e;
  e.t_ns = 5'000'000'000;
  e.what = "start_command";
  e.detail = "start_engine";
  std::string line;
  AppendEventCsv(e, line);
  line.pop_back();
  CHECK(Split(line).size() == Split(EventsCsvHeader()).size());
  CHECK(Split(line)[1] == "transition");
}
