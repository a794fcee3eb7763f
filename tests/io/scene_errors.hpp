#pragma once
// Scenes given as YAML text and edited to be wrong, and the messages they fail with: the tests
// of bad scene files (scene_loader_test, bad_input_test).
#include <catch2/catch.hpp>

#include <string>

#include "dem/model.hpp"

namespace dem::test {

// `yaml` with the first occurrence of `from` replaced by `to` (the test fails where there is
// none: an edit that misses would test the unedited scene).
inline std::string edit(std::string yaml, const std::string& from, const std::string& to) {
  const auto at = yaml.find(from);
  REQUIRE(at != std::string::npos);
  yaml.replace(at, from.size(), to);
  return yaml;
}

// The error message of a scene that must fail to load, read as the file "scene.yaml".
inline std::string errorOf(const std::string& yaml) {
  auto m = loadModelFromString(yaml, "scene.yaml");
  REQUIRE_FALSE(m.ok());
  return m.error().message;
}

inline bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace dem::test

// The scene fails with a message containing `part` (the message is shown when it does not).
#define CHECK_ERROR(yaml, part)                                  \
  do {                                                           \
    const std::string message_ = dem::test::errorOf(yaml);       \
    INFO(message_);                                              \
    CHECK(dem::test::contains(message_, part));                  \
  } while (0)
