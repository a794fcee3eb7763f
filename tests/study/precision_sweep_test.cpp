// The accuracy study's pair_results sweep: the other precision through the reference bed, at
// the reference's step or at each of a list of steps (repeats of one bed's drag), and the
// errors of a sweep that cannot mean anything (the reference's own precision, a value twice,
// a precision that does not exist).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dem/studies/accuracy_study.hpp"

namespace fs = std::filesystem;

namespace {

// a study of tests/study/tiny_scene.yaml with `sweep` as its sweep, written in the build tree
dem::Result<dem::AccuracyStudy> studyWith(const std::string& name, const std::string& sweep) {
  const fs::path p = fs::path(DEM_BINARY_DIR) / (name + ".yaml");
  {
    std::ofstream f(p);
    f << "scene: " << DEM_SOURCE_DIR << "/tests/study/tiny_scene.yaml\noutput: out/" << name
      << "\nnoise_seeds: [1, 2]\nsweep:\n" << sweep;
  }
  auto st = dem::loadAccuracyStudy(p.string());
  fs::remove(p);
  return st;
}

std::vector<std::string> names(const dem::AccuracyStudy& st) {
  std::vector<std::string> out;
  for (const auto& p : st.points) out.push_back(p.name);
  return out;
}

}  // namespace

TEST_CASE("the pair_results sweep runs the other precision through the reference bed",
          "[study][precision]") {
  auto st = studyWith("precision_list", "  pair_results: [double]\n");
  INFO((st.ok() ? std::string() : st.error().message));
  REQUIRE(st.ok());
  REQUIRE(st->reference.pairResults == dem::PairResultPrecision::Single);
  REQUIRE(st->points.size() == 3);
  const dem::AccuracyPoint& p = st->points.back();
  CHECK(p.name == "pair_results_double");
  CHECK(p.setting == "pair_results");
  CHECK(p.value == "double");
  CHECK(p.reuseBed);
  CHECK(p.s.dtFraction == st->reference.dtFraction);
  auto cfg = dem::pointConfig(*st, p);
  REQUIRE(cfg.ok());
  CHECK(cfg->scene.model->precision.resolvedPairResults() == dem::PairResultPrecision::Double);
  auto ref = dem::pointConfig(*st, st->points.front());
  REQUIRE(ref.ok());
  CHECK(ref->scene.model->precision.resolvedPairResults() == dem::PairResultPrecision::Single);
}

TEST_CASE("the pair_results sweep as a map runs each precision at each step listed",
          "[study][precision]") {
  auto st = studyWith("precision_map",
                      "  pair_results: {precisions: [double], dt_fractions: [0.1, 0.100001]}\n"
                      "  dt_fraction: [0.100001]\n");
  INFO((st.ok() ? std::string() : st.error().message));
  REQUIRE(st.ok());
  const std::vector<std::string> n = names(*st);
  CHECK(n == std::vector<std::string>{"reference_seed_1", "reference_seed_2",
                                      "dt_fraction_0.100001", "pair_results_double_dt_fraction_0.1",
                                      "pair_results_double_dt_fraction_0.100001"});
  CHECK(st->points[4].s.dtFraction == 0.100001);
  CHECK(st->points[4].s.pairResults == dem::PairResultPrecision::Double);
  CHECK(st->points[4].reuseBed);
}

TEST_CASE("a pair_results sweep that cannot mean anything is an error naming the key",
          "[study][precision]") {
  auto own = studyWith("precision_own", "  pair_results: [single]\n");
  REQUIRE_FALSE(own.ok());
  CHECK(own.error().message.find("'single' is the reference's precision") != std::string::npos);
  auto bad = studyWith("precision_bad", "  pair_results: [quad]\n");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().message.find("pair_results[0]: expected single or double, got 'quad'") !=
        std::string::npos);
  auto twice = studyWith("precision_twice", "  pair_results: [double, double]\n");
  REQUIRE_FALSE(twice.ok());
  CHECK(twice.error().message.find("'pair_results_double' is swept twice") != std::string::npos);
  auto key = studyWith("precision_key", "  pair_results: {precision: [double]}\n");
  REQUIRE_FALSE(key.ok());
  CHECK(key.error().message.find("precisions") != std::string::npos);
}
