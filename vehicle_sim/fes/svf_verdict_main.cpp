// svf_verdict: the verdict of an SVF run from its two run folders (vehicle_sim's and flight_sw's),
// judged by the same pass criteria as the FES. Writes DIR/summary.json and prints one line.
//   svf_verdict --mission M --vehicle-run out/svf/vsim --fsw-run out/svf/fsw --out out/svf
#include <cstdio>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/cli/command_line.hpp"
#include "vehicle_sim/fes/fes_runner.hpp"

namespace {
nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  return nlohmann::json::parse(in);
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"svf_verdict: pass/fail of an SVF run from both processes' run folders"};
  std::string mission, vrun, frun, out;
  app.add_option("--mission", mission)->required();
  app.add_option("--vehicle-run", vrun)->required();
  app.add_option("--fsw-run", frun)->required();
  app.add_option("--out", out, "folder for the combined summary.json")->required();
  fsvf::AddVersionFlag(app, "svf_verdict");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  try {
    const fsvf::fes::FesMission m = fsvf::fes::LoadFesMission(mission);
    const nlohmann::json v = ReadJson(vrun + "/summary.json");
    const nlohmann::json f = ReadJson(frun + "/summary.json");
    fsvf::fes::FlightFacts facts;
    const auto& pads = m.fsw.targets.pads;
    if (v.value("touched_down", false)) {
      const auto& td = v["touchdown"];
      const fsvf::Vec3 r(td["r_I_m"][0].get<double>(), td["r_I_m"][1].get<double>(),
                         td["r_I_m"][2].get<double>());
      const int pad = fsvf::fsw::FindPad(pads, m.criteria.landing_pad);
      facts.touched_down = true;
      facts.landing_error_m = (r - pads[static_cast<std::size_t>(pad)].r_I_m).tail<2>().norm();
      facts.touchdown_vz_mps = -td["vertical_speed_mps"].get<double>();
      facts.tilt_deg = td["tilt_deg"].get<double>();
      facts.rate_norm_dps = td["rate_norm_degps"].get<double>();
    }
    const auto& fl = f["flight"];
    for (const auto& p : fl["plans"]) {
      if (p["event"] != "plan_applied") continue;
      ++facts.plans_applied;
      facts.plan_reasons.push_back(p["reason"].get<std::string>());
      facts.min_error_used |= p["what"] == "min_landing_error";
    }
    facts.emergency = fl.value("emergency", false);
    facts.final_mode = fl.value("final_mode", -1);
    facts.max_altitude_m = v.value("max_altitude_m", 0.0);
    facts.ever_airborne = v.value("ever_airborne", false);
    fsvf::fes::Verdict verdict = fsvf::fes::Evaluate(m.criteria, facts);
    const bool valid = v.value("valid", false) && f.value("valid", false);
    const bool streams_match = v.value("command_digest", "") == f.value("command_digest", "");
    if (!valid) verdict.failures.push_back("run invalid: " + v.value("invalid_reason", std::string()) + " " + f.value("invalid_reason", std::string()));
    nlohmann::json s = {{"mission", m.sim.mission.name},   {"mode", v.value("mode", "")},
                        {"valid", valid},                  {"pass", verdict.pass && valid},
                        {"failures", verdict.failures},    {"landing_error_m", facts.landing_error_m},
                        {"touchdown_vz_mps", facts.touchdown_vz_mps}, {"tilt_deg", facts.tilt_deg},
                        {"rate_norm_dps", facts.rate_norm_dps}, {"plans_applied", facts.plans_applied},
                        {"command_digest", f.value("command_digest", "")},
                        {"command_streams_match", streams_match},
                        {"fuel_used_kg", v.contains("touchdown") ? v["touchdown"].value("fuel_used_kg", 0.0) : 0.0},
                        {"vehicle_sim", v},                {"flight_sw", f}};
    std::ofstream(out + "/summary.json") << s.dump(2) << '\n';
    std::printf("%s (SVF %s): %s  landing error %.3f m  vz %.3f m/s  tilt %.2f deg  plans %d  digest %s%s\n",
                m.sim.mission.name.c_str(), v.value("mode", "").c_str(),
                (verdict.pass && valid) ? "PASS" : "FAIL", facts.landing_error_m,
                facts.touchdown_vz_mps, facts.tilt_deg, facts.plans_applied,
                f.value("command_digest", "").c_str(),
                (streams_match || v.value("mode", "") != "lockstep") ? "" : " (streams differ)");
    for (const auto& x : verdict.failures) std::printf("  - %s\n", x.c_str());
    return (verdict.pass && valid) ? 0 : 1;
  } catch (const fsvf::ConfigError& e) {
    std::cerr << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "svf_verdict: " << e.what() << '\n';
    return 2;
  }
}
