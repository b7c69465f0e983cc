#include "common/mat/log_mat.hpp"

#include <matio.h>
#include <unistd.h>

#include <array>
#include <bit>
#include <catch2/catch.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

using namespace fsvf::mat;
namespace fs = std::filesystem;

namespace {

// A fresh folder per test case, removed at the end.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& tag)
      : path(fs::temp_directory_path() / ("fsvf_mat_test_" + std::to_string(getpid()) + "_" + tag)) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

void WriteFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// 17 significant digits: enough to round-trip any double.
std::string Digits17(double x) {
  std::array<char, 40> b{};
  const auto r = std::to_chars(b.data(), b.data() + b.size(), x, std::chars_format::general, 17);
  return std::string(b.data(), r.ptr);
}

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatPtr = std::unique_ptr<mat_t, MatCloser>;
using VarPtr = std::unique_ptr<matvar_t, VarFreer>;

std::vector<double> Doubles(matvar_t* struct_var, const char* field) {
  matvar_t* f = Mat_VarGetStructFieldByName(struct_var, field, 0);
  REQUIRE(f != nullptr);
  REQUIRE(f->class_type == MAT_C_DOUBLE);
  REQUIRE(f->rank == 2);
  CHECK(f->dims[1] == 1);  // a column vector
  const auto* d = static_cast<const double*>(f->data);
  return std::vector<double>(d, d + f->dims[0]);
}

std::string Chars(matvar_t* struct_var, const char* field) {
  matvar_t* f = Mat_VarGetStructFieldByName(struct_var, field, 0);
  REQUIRE(f != nullptr);
  REQUIRE(f->class_type == MAT_C_CHAR);
  if (f->data == nullptr) return "";
  return std::string(static_cast<const char*>(f->data), f->nbytes);
}

std::vector<std::string> FieldNames(matvar_t* struct_var) {
  const unsigned n = Mat_VarGetNumberOfFields(struct_var);
  char* const* names = Mat_VarGetStructFieldnames(struct_var);
  return std::vector<std::string>(names, names + n);
}

std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

std::string ErrorOf(const fs::path& csv) {
  try {
    (void)ReadCsvLog(csv);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("A CSV log reads back from logs.mat bit-exact, with valid field names and units", "[mat]") {
  TempDir dir("bitexact");
  // Values that need all 17 digits, extremes, a subnormal, -0 and a NaN payload as our logs print it.
  const std::vector<double> v = {0.1 + 0.2,  1.0 / 3.0, -2.0 / 3.0, 123456.78901234567,
                                 std::numeric_limits<double>::max(), std::numeric_limits<double>::denorm_min(),
                                 -0.0, 1e-300};
  std::string csv = "t {s},r_up {m},v-east {m/s},2nd {-},end {kg/m^3}\n";
  for (std::size_t i = 0; i < v.size(); ++i) {
    csv += Digits17(0.01 * static_cast<double>(i)) + "," + Digits17(v[i]) + "," + Digits17(-v[i]) + "," +
           std::to_string(i) + "," + (i == 0 ? "nan" : Digits17(v[i] * 3.0)) + "\n";
  }
  WriteFile(dir.path / "log.csv", csv);

  const fs::path out = WriteRunLogsMat(dir.path);
  CHECK(out == dir.path / "logs.mat");
  CHECK_FALSE(fs::exists(dir.path / "logs.mat.tmp"));

  MatPtr mat(Mat_Open(out.c_str(), MAT_ACC_RDONLY));
  REQUIRE(mat != nullptr);
  CHECK(Mat_GetVersion(mat.get()) == MAT_FT_MAT5);
  VarPtr sim(Mat_VarRead(mat.get(), "sim"));
  REQUIRE(sim != nullptr);
  CHECK(sim->class_type == MAT_C_STRUCT);
  CHECK(FieldNames(sim.get()) == std::vector<std::string>{"t", "r_up", "v_east", "x2nd", "xend", "units"});
  CHECK(VarPtr(Mat_VarRead(mat.get(), "flight")) == nullptr);  // no flight_log.csv in the folder

  const auto t = Doubles(sim.get(), "t");
  const auto r_up = Doubles(sim.get(), "r_up");
  const auto v_east = Doubles(sim.get(), "v_east");
  const auto idx = Doubles(sim.get(), "x2nd");
  const auto rho = Doubles(sim.get(), "xend");
  REQUIRE(r_up.size() == v.size());
  REQUIRE(t.size() == v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    INFO("row " << i);
    CHECK(Bits(t[i]) == Bits(0.01 * static_cast<double>(i)));
    CHECK(Bits(r_up[i]) == Bits(v[i]));
    CHECK(Bits(v_east[i]) == Bits(-v[i]));
    CHECK(idx[i] == static_cast<double>(i));
    if (i == 0) {
      CHECK(std::isnan(rho[i]));
    } else {
      CHECK(Bits(rho[i]) == Bits(v[i] * 3.0));
    }
  }

  matvar_t* units = Mat_VarGetStructFieldByName(sim.get(), "units", 0);
  REQUIRE(units != nullptr);
  CHECK(FieldNames(units) == std::vector<std::string>{"t", "r_up", "v_east", "x2nd", "xend"});
  CHECK(Chars(units, "t") == "s");
  CHECK(Chars(units, "v_east") == "m/s");
  CHECK(Chars(units, "x2nd") == "-");
  CHECK(Chars(units, "xend") == "kg/m^3");
}

TEST_CASE("A run folder's simulator and flight logs become the structs sim and flight", "[mat]") {
  TempDir dir("svf");
  // SVF layout: each process's log in its own subfolder, converted from the top folder.
  WriteFile(dir.path / "vehicle_sim" / "log.csv", "t {s},mass {kg}\n0,61.6\n0.01,61.599\n");
  WriteFile(dir.path / "flight_sw" / "flight_log.csv", "t {s},mode {-},thrust_cmd {N}\n0,-1,0\n");
  const fs::path out = WriteRunLogsMat(dir.path);
  MatPtr mat(Mat_Open(out.c_str(), MAT_ACC_RDONLY));
  REQUIRE(mat != nullptr);
  VarPtr sim(Mat_VarRead(mat.get(), "sim"));
  VarPtr flight(Mat_VarRead(mat.get(), "flight"));
  REQUIRE(sim != nullptr);
  REQUIRE(flight != nullptr);
  CHECK(Doubles(sim.get(), "mass") == std::vector<double>{61.6, 61.599});
  CHECK(Doubles(flight.get(), "mode") == std::vector<double>{-1.0});
  CHECK(Chars(Mat_VarGetStructFieldByName(flight.get(), "units", 0), "thrust_cmd") == "N");
}

TEST_CASE("A log with a header and no rows gives empty columns", "[mat]") {
  TempDir dir("empty");
  WriteFile(dir.path / "flight_log.csv", "t {s},mode {-}\n");
  MatPtr mat(Mat_Open(WriteRunLogsMat(dir.path).c_str(), MAT_ACC_RDONLY));
  REQUIRE(mat != nullptr);
  VarPtr flight(Mat_VarRead(mat.get(), "flight"));
  REQUIRE(flight != nullptr);
  CHECK(Doubles(flight.get(), "t").empty());
}

TEST_CASE("A malformed CSV log is rejected with its file, line and reason", "[mat]") {
  TempDir dir("malformed");
  const fs::path csv = dir.path / "log.csv";
  const std::string f = csv.string();

  WriteFile(csv, "t {s},r_up {m}\n0,1\n0.01\n");
  CHECK(ErrorOf(csv) == f + ":3: expected 2 fields, got 1");
  WriteFile(csv, "t {s},r_up {m}\n0,1\n0.01,2\n0.02,1.5x\n");
  CHECK(ErrorOf(csv) == f + ":4: column 2 'r_up': '1.5x' is not a number");
  WriteFile(csv, "t {s},r_up {m}\n0,\n");
  CHECK(ErrorOf(csv) == f + ":2: column 2 'r_up': '' is not a number");
  WriteFile(csv, "t {s},t {m}\n");
  CHECK(ErrorOf(csv) == f + ":1: duplicate column 't'");
  WriteFile(csv, "t {s,r_up {m}\n");
  CHECK(ErrorOf(csv) == f + ":1: column 1 't {s': unit not closed by '}'");
  WriteFile(csv, "");
  CHECK(ErrorOf(csv) == f + ":1: no header line");

  // The run-folder conversion passes the error on and leaves no logs.mat behind.
  WriteFile(csv, "t {s},r_up {m}\n0,1\n0.01,abc\n");
  REQUIRE_THROWS_WITH(WriteRunLogsMat(dir.path), f + ":3: column 2 'r_up': 'abc' is not a number");
  CHECK_FALSE(fs::exists(dir.path / "logs.mat"));
}

TEST_CASE("A run folder without logs is an error naming the folder", "[mat]") {
  TempDir dir("nologs");
  REQUIRE_THROWS_WITH(WriteRunLogsMat(dir.path),
                      dir.path.string() + ": no log.csv or flight_log.csv to write to logs.mat");
}

TEST_CASE("Column names become unique MATLAB identifiers of at most 63 characters", "[mat]") {
  const std::string long_name(70, 'a');
  const auto n = MatlabNames({"r_up", "r up", "r-up", "_x", "", "if", long_name, long_name}, {"units"});
  CHECK(n[0] == "r_up");
  CHECK(n[1] == "r_up_2");
  CHECK(n[2] == "r_up_3");
  CHECK(n[3] == "x_x");
  CHECK(n[4] == "x");
  CHECK(n[5] == "xif");
  CHECK(n[6] == std::string(63, 'a'));
  CHECK(n[7] == std::string(61, 'a') + "_2");
  CHECK(MatlabNames({"units"}, {"units"})[0] == "units_2");
}
