// Prints the generated part of docs/icd.md (frame layout, message tables, hashes, link budget).
//   link_icd            print to stdout
//   link_icd --check F  exit 1 if F does not contain exactly the generated text
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "common/cli/command_line.hpp"
#include "link/icd.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Prints the generated tables of the link ICD (docs/icd.md) from the field tables."};
  fsvf::ShowDefaults(app);
  std::string check;
  app.add_option("--check", check, "ICD markdown file to compare with the generated text");
  fsvf::AddVersionFlag(app, "link_icd");
  if (const auto code = fsvf::ParseCommandLine(app, argc, argv)) return *code;
  const std::string gen = fsvf::link::IcdGenerated();
  if (check.empty()) {
    std::cout << gen;
    return 0;
  }
  std::ifstream in(check);
  if (!in) {
    std::cerr << check << ": cannot open\n";
    return 2;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  if (ss.str().find(gen) == std::string::npos) {
    std::cerr << check << ": generated section is stale; regenerate it with link_icd\n";
    return 1;
  }
  std::cout << check << ": up to date\n";
  return 0;
}
