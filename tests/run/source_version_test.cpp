// Every result records the build that made it (summary.json "engine_version"): the git commit
// of the source, 12 hex digits, "+dirty" with uncommitted changes ("+unchecked" when git
// could not tell), or "unknown" outside a checkout. A study whose points were run by
// different builds can then be told apart.
#include <catch2/catch.hpp>

#include <cctype>
#include <string>

#include "dem/version.hpp"

TEST_CASE("the engine knows the source it was built from") {
  const std::string v = dem::sourceVersion();
  INFO("sourceVersion() = " << v);
  if (v == "unknown") return;  // built from a tarball
  const std::string rev = v.substr(0, v.find('+'));
  const std::string suffix = v.substr(rev.size());
  CHECK((suffix.empty() || suffix == "+dirty" || suffix == "+unchecked"));
  REQUIRE(rev.size() == 12);
  for (char c : rev) CHECK(std::isxdigit(static_cast<unsigned char>(c)));
}
