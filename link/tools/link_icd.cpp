// Prints the generated part of docs/icd.md (frame layout, message tables, hashes, link budget).
//   link_icd            print to stdout
//   link_icd --check F  exit 1 if F does not contain exactly the generated text
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "link/icd.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Prints the generated tables of the link ICD (docs/icd.md) from the field tables."};
  std::string check;
  bool version = false;
  app.add_option("--check", check, "ICD markdown file to compare with the generated text");
  app.add_flag("--version", version, "print the version and git revision");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the error
    return code == 0 ? 0 : 2;
  }
  if (version) {
    std::printf("link_icd %s (%s)\n", FSVF_VERSION, FSVF_GIT_REVISION);
    return 0;
  }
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
