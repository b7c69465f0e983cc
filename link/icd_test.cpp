// docs/icd.md must contain exactly what the field tables generate (and so every field).
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>

#include "link/icd.hpp"
#include "link/schema.hpp"

using namespace fsvf::link;

TEST_CASE("docs/icd.md contains the generated tables, so it lists every field of every message",
          "[link][icd]") {
  std::ifstream in(std::string(FSVF_SOURCE_DIR) + "/docs/icd.md");
  REQUIRE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  const std::string gen = IcdGenerated();
  INFO("regenerate with: build/bin/link_icd, and paste between the markers");
  CHECK(doc.find(gen) != std::string::npos);
  for (const MessageDesc& m : kMessages) {
    for (const FieldDesc& f : m.fields) CHECK(gen.find("| `" + std::string(f.name) + "` |") != std::string::npos);
  }
}
