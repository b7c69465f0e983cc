#include "common/mat/log_mat.hpp"

#include <matio.h>

#include <array>
#include <cctype>
#include <charconv>
#include <fstream>
#include <memory>
#include <set>
#include <stdexcept>
#include <system_error>

namespace fsvf::mat {
namespace {

constexpr std::size_t kMaxNameLength = 63;  // MATLAB's namelengthmax

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Our logs never quote fields, so a plain split is the whole CSV grammar we accept.
std::vector<std::string_view> Split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(Trim(line.substr(start, comma == std::string_view::npos ? line.npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

[[noreturn]] void Fail(const std::filesystem::path& file, std::size_t line, const std::string& why) {
  throw std::runtime_error(file.string() + ":" + std::to_string(line) + ": " + why);
}

bool IsKeyword(const std::string& s) {
  static const std::set<std::string> kKeywords = {
      "break", "case", "catch", "classdef", "continue", "else", "elseif", "end", "for", "function",
      "global", "if", "otherwise", "parfor", "persistent", "return", "spmd", "switch", "try", "while"};
  return kKeywords.count(s) != 0;
}

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatPtr = std::unique_ptr<mat_t, MatCloser>;
using VarPtr = std::unique_ptr<matvar_t, VarFreer>;

// A 1xN char array; matio copies the text.
VarPtr CharVar(const std::string& name, const std::string& text) {
  std::array<std::size_t, 2> dims{1, text.size()};
  std::string copy = text;  // Mat_VarCreate takes void*, not const void*
  return VarPtr(Mat_VarCreate(name.c_str(), MAT_C_CHAR, MAT_T_UINT8, 2, dims.data(),
                              copy.empty() ? nullptr : copy.data(), 0));
}

// A 1x1 struct with the given fields, each set from `make(i)`.
template <class Make>
VarPtr StructVar(const std::string& name, const std::vector<std::string>& fields, Make make) {
  std::vector<const char*> cfields;
  cfields.reserve(fields.size() + 1);
  for (const auto& f : fields) cfields.push_back(f.c_str());
  cfields.push_back(nullptr);  // Mat_VarCreateStruct2 reads names up to a null
  std::array<std::size_t, 2> dims{1, 1};
  VarPtr s(Mat_VarCreateStruct2(name.c_str(), 2, dims.data(), cfields.data()));
  if (!s) return s;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    VarPtr f = make(i);
    if (!f) return VarPtr();
    // The struct owns the field from here on (a fresh struct has no previous field to free).
    Mat_VarFree(Mat_VarSetStructFieldByIndex(s.get(), i, 0, f.release()));
  }
  return s;
}

}  // namespace

CsvLog ReadCsvLog(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(csv.string() + ": cannot open for reading");
  CsvLog log;
  std::string line;
  if (!std::getline(in, line) || Trim(line).empty()) Fail(csv, 1, "no header line");
  std::set<std::string_view> seen;
  const auto header = Split(line);
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string_view cell = header[i];
    std::string_view name = cell;
    std::string_view unit;
    const std::size_t brace = cell.find('{');
    if (brace != std::string_view::npos) {
      if (cell.back() != '}') Fail(csv, 1, "column " + std::to_string(i + 1) + " '" + std::string(cell) + "': unit not closed by '}'");
      name = Trim(cell.substr(0, brace));
      unit = Trim(cell.substr(brace + 1, cell.size() - brace - 2));
    }
    if (name.empty()) Fail(csv, 1, "column " + std::to_string(i + 1) + " has no name");
    log.names.emplace_back(name);
    log.units.emplace_back(unit);
  }
  for (const auto& n : log.names) {
    if (!seen.insert(n).second) Fail(csv, 1, "duplicate column '" + n + "'");
  }
  log.columns.resize(log.names.size());
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (Trim(line).empty()) continue;  // a trailing blank line is not data
    const auto fields = Split(line);
    if (fields.size() != log.names.size()) {
      Fail(csv, line_no, "expected " + std::to_string(log.names.size()) + " fields, got " +
                             std::to_string(fields.size()));
    }
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string_view f = fields[i];
      double x = 0.0;
      // from_chars is correctly rounded: a shortest-round-trip or 17-digit field reads back bit-exact.
      const auto r = std::from_chars(f.data(), f.data() + f.size(), x);
      if (f.empty() || r.ec != std::errc() || r.ptr != f.data() + f.size()) {
        Fail(csv, line_no, "column " + std::to_string(i + 1) + " '" + log.names[i] + "': '" +
                               std::string(f) + "' is not a number");
      }
      log.columns[i].push_back(x);
    }
  }
  if (in.bad()) throw std::runtime_error(csv.string() + ": read error");
  return log;
}

std::vector<std::string> MatlabNames(const std::vector<std::string>& names,
                                     const std::vector<std::string>& reserved) {
  std::set<std::string> used(reserved.begin(), reserved.end());
  std::vector<std::string> out;
  out.reserve(names.size());
  for (const auto& raw : names) {
    std::string s;
    for (const char c : raw) {
      const auto u = static_cast<unsigned char>(c);
      s.push_back(std::isalnum(u) != 0 || c == '_' ? c : '_');
    }
    if (s.empty() || std::isalpha(static_cast<unsigned char>(s.front())) == 0 || IsKeyword(s)) {
      s.insert(s.begin(), 'x');
    }
    if (s.size() > kMaxNameLength) s.resize(kMaxNameLength);
    std::string candidate = s;
    for (int k = 2; used.count(candidate) != 0; ++k) {
      std::string suffix(1, '_');  // not "_" + to_string(k): GCC 12 -Wrestrict false positive
      suffix += std::to_string(k);
      candidate = s.substr(0, kMaxNameLength - suffix.size()) + suffix;
    }
    used.insert(candidate);
    out.push_back(candidate);
  }
  return out;
}

void WriteLogsMat(const std::filesystem::path& mat_file, const std::vector<MatStruct>& structs) {
  const std::string file = mat_file.string();
  const std::filesystem::path tmp = mat_file.string() + ".tmp";
  {
    MatPtr mat(Mat_CreateVer(tmp.c_str(), nullptr, MAT_FT_MAT5));
    if (!mat) throw std::runtime_error(file + ": cannot create MAT file");
    for (const MatStruct& st : structs) {
      const CsvLog& log = st.log;
      const std::vector<std::string> fields = MatlabNames(log.names, {"units"});
      std::vector<std::string> all = fields;
      all.emplace_back("units");
      VarPtr var = StructVar(st.name, all, [&](std::size_t i) -> VarPtr {
        if (i == fields.size()) {
          return StructVar("units", fields, [&](std::size_t j) { return CharVar(fields[j], log.units[j]); });
        }
        const std::vector<double>& col = log.columns[i];
        std::array<std::size_t, 2> dims{col.size(), 1};
        // matio copies the column (opt 0): the variable owns its data, freed with the struct.
        return VarPtr(Mat_VarCreate(fields[i].c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims.data(),
                                    const_cast<double*>(col.data()), 0));
      });
      if (!var) throw std::runtime_error(file + ": cannot build struct '" + st.name + "'");
      if (Mat_VarWrite(mat.get(), var.get(), MAT_COMPRESSION_ZLIB) != 0) {
        throw std::runtime_error(file + ": cannot write struct '" + st.name + "'");
      }
    }
    if (Mat_Close(mat.release()) != 0) throw std::runtime_error(file + ": cannot close MAT file");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, mat_file, ec);
  if (ec) throw std::runtime_error(file + ": cannot rename from " + tmp.string() + ": " + ec.message());
}

std::filesystem::path WriteRunLogsMat(const std::filesystem::path& run_dir) {
  struct Source {
    const char* var;
    const char* file;
    const char* svf_subfolder;
  };
  static constexpr std::array<Source, 2> kSources{{{"sim", "log.csv", "vehicle_sim"},
                                                    {"flight", "flight_log.csv", "flight_sw"}}};
  std::vector<MatStruct> structs;
  for (const Source& s : kSources) {
    std::filesystem::path p = run_dir / s.file;
    if (!std::filesystem::exists(p)) p = run_dir / s.svf_subfolder / s.file;
    if (std::filesystem::exists(p)) structs.push_back({s.var, ReadCsvLog(p)});
  }
  if (structs.empty()) {
    throw std::runtime_error(run_dir.string() + ": no log.csv or flight_log.csv to write to logs.mat");
  }
  std::filesystem::path out = run_dir / "logs.mat";  // not const: returned by move
  WriteLogsMat(out, structs);
  return out;
}

}  // namespace fsvf::mat
