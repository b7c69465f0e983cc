// The live progress line: what it says of a flight log row, and once a second at most.
#include "flight_sw/app/progress.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

using namespace fsvf;

TEST_CASE("a progress line: time, mode, height and distance to the landing pad, speed, plan", "[app][progress]") {
  const app::ProgressLine p(nullptr, {{"takeoff", Vec3::Zero()}, {"landing", Vec3(0.0, 30.0, 40.0)}});
  fsw::FlightLogRow row;
  row.t_ns = SecondsToNs(12.34);
  row.mode = 2;
  row.r_I_m = Vec3(45.25, 0.0, 0.0);  // to tenths, half away from zero: 45.3
  row.v_I_mps = Vec3(0.0, 3.0, 4.0);
  row.landing_pad = 1;
  row.active_plan_id = 3;
  CHECK(p.Format(row) == "t   12.3 s  optimal           45.3 m up,   50.0 m from landing    5.0 m/s  plan 3");
  row.active_plan_id = 0;
  row.mode = -1;
  row.landing_pad = 7;  // not a pad of the mission
  CHECK(p.Format(row) == "t   12.3 s  engine_off      pad ?    5.0 m/s  no plan");
}

TEST_CASE("progress: the first row at once, then at most one line a second", "[app][progress]") {
  std::FILE* f = std::tmpfile();
  REQUIRE(f != nullptr);
  app::ProgressLine p(f, {{"landing", Vec3::Zero()}});
  fsw::FlightLogRow row;
  for (int k = 0; k < 100; ++k) {  // 100 rows within far less than a second of wall time
    row.t_ns = TimeNs{k} * 10 * kNsPerMs;
    p.OnRow(row);
  }
  std::rewind(f);
  int lines = 0;
  for (int c; (c = std::fgetc(f)) != EOF;) lines += c == '\n';
  CHECK(lines == 1);
  std::fclose(f);
}
