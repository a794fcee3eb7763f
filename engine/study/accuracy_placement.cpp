// Placing a scene on an accuracy study (dem/studies/accuracy_study.hpp): which study speaks for
// it, and where its settings sit on that study's results.
#include "dem/studies/accuracy_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "study/accuracy_settings.hpp"
#include "study/study_csv.hpp"

namespace dem {

Result<StudyChoice> chooseAccuracyStudy(const std::string& sceneName, int64_t particles,
                                        const std::vector<std::string>& studyCsvs) {
  struct Candidate {
    std::string path, scene;
    double particles;
  };
  std::vector<Candidate> readable;
  std::string skipped;
  for (const std::string& path : studyCsvs) {
    std::ifstream in(path);
    std::string line;
    if (!in || !std::getline(in, line)) {
      skipped += " " + path + " (not readable)";
      continue;
    }
    Csv csv;
    csv.header = splitCsv(line);
    const int isRef = csv.col("is_reference"), scene = csv.col("scene"),
              count = csv.col("particles");
    if (isRef < 0 || scene < 0 || count < 0) {
      skipped += " " + path + " (not a study.csv)";
      continue;
    }
    bool found = false;
    while (std::getline(in, line)) {
      const std::vector<std::string> r = splitCsv(line);
      const int need = std::max({isRef, scene, count});
      if (int(r.size()) > need && r[std::size_t(isRef)] == "1") {
        readable.push_back({path, r[std::size_t(scene)], std::strtod(r[std::size_t(count)].c_str(), nullptr)});
        found = true;
        break;
      }
    }
    if (!found) skipped += " " + path + " (no reference run)";
  }
  if (readable.empty())
    return Error{"no accuracy study to place the scene on" +
                 (skipped.empty() ? std::string(" (none given)") : ":" + skipped)};
  for (const Candidate& c : readable)
    if (c.scene == sceneName) return StudyChoice{c.path, "made on this scene (" + sceneName + ")"};
  const Candidate* best = &readable.front();
  if (particles > 0) {
    auto distance = [&](const Candidate& c) {
      return c.particles > 0 ? std::abs(std::log(c.particles / double(particles))) : 1e300;
    };
    for (const Candidate& c : readable)
      if (distance(c) < distance(*best)) best = &c;
  }
  char b[256];
  if (particles > 0)
    std::snprintf(b, sizeof b, "the nearest bed size: %.0f particles against this scene's %lld",
                  best->particles, (long long)particles);
  else
    std::snprintf(b, sizeof b, "the first study (this scene's particle count is not known)");
  return StudyChoice{best->path, std::string(b) + "; made on " + best->scene};
}

Result<std::vector<AccuracyNote>> placeOnAccuracyStudy(const PlateDragConfig& scene,
                                                       const BedSizes& bed,
                                                       const std::string& studyCsv) {
  std::ifstream in(studyCsv);
  if (!in) return Error{studyCsv + ": no study results here"};
  Csv csv;
  std::string line;
  if (!std::getline(in, line)) return Error{studyCsv + ": empty"};
  csv.header = splitCsv(line);
  while (std::getline(in, line))
    if (!line.empty()) csv.rows.push_back(splitCsv(line));
  for (const char* c : {"setting", "value", "is_reference", "dt_fraction", "kn_N_per_m", "d50_m",
                        "skin_fraction", "error", "worst_measure", "worst_z", "rel_dev_mean_drag_N",
                        "z_mean_drag_N", "scene"})
    if (csv.col(c) < 0) return Error{studyCsv + ": not a study.csv (no column '" + c + "')"};
  auto field = [&](const std::vector<std::string>& r, const char* c) {
    const int i = csv.col(c);
    return i >= 0 && i < int(r.size()) ? r[i] : std::string();
  };
  auto number = [&](const std::vector<std::string>& r, const char* c) {
    const std::string v = field(r, c);
    return v.empty() ? std::nan("") : std::strtod(v.c_str(), nullptr);
  };
  const std::vector<std::string>* ref = nullptr;
  int repeats = 0;
  for (const auto& r : csv.rows) {
    if (field(r, "is_reference") == "1") ref = &r;
    repeats += field(r, "setting") == "reference";
  }
  if (!ref) return Error{studyCsv + ": the reference run is not in the study's results"};
  std::vector<AccuracyNote> out;
  char b[512];
  std::snprintf(b, sizeof b, "study %s (scene %s, noise from %d packings)", studyCsv.c_str(),
                field(*ref, "scene").c_str(), repeats);
  out.push_back({b, false});

  // a point's verdict in words: <F_D> shift and the worst measure
  auto verdict = [&](const std::vector<std::string>& r) {
    std::snprintf(b, sizeof b, "<F_D> %+.1f%% (%.1f noise spreads)", 100.0 * number(r, "rel_dev_mean_drag_N"),
                  number(r, "z_mean_drag_N"));
    std::string s = b;
    if (field(r, "error") == "1") {
      std::snprintf(b, sizeof b, "; %s off by %.1f noise spreads: above the noise floor",
                    field(r, "worst_measure").c_str(), number(r, "worst_z"));
      s += b;
    } else {
      s += "; every measure within the noise";
    }
    return s;
  };
  const Model& m = *scene.scene.model;
  const AccuracySettings here = settingsOf(m, bed);
  struct Numeric {
    const char* setting;
    const char* column;
    double value;
    const char* unit;
    double show;  // display factor (m to mm for D50)
  };
  const Numeric numeric[] = {
      {"dt_fraction", "dt_fraction", here.dtFraction, " t_c", 1.0},
      {"kn", "kn_N_per_m", here.kn, " N/m", 1.0},
      {"size (D50)", "d50_m", bed.dMedian, " mm", 1e3},
      {"skin_fraction", "skin_fraction", here.skinFraction, " d_min", 1.0}};
  for (const Numeric& n : numeric) {
    if (!(n.value > 0.0)) {
      std::snprintf(b, sizeof b, "%-14s not known for this scene", n.setting);
      out.push_back({b, false});
      continue;
    }
    // the studied values of this setting, the reference's included (within the noise)
    struct P {
      double v;
      const std::vector<std::string>* row;
    };
    std::vector<P> pts{{number(*ref, n.column), nullptr}};
    for (const auto& r : csv.rows)
      if (field(r, "setting") == (std::string(n.setting) == "size (D50)" ? "size_scale" : n.setting))
        pts.push_back({number(r, n.column), &r});
    std::sort(pts.begin(), pts.end(), [](const P& a, const P& c) { return a.v < c.v; });
    const double v = n.value;
    auto same = [](double a, double c) { return std::fabs(a - c) <= 0.01 * std::max(std::fabs(a), std::fabs(c)); };
    const double f = n.show;
    std::snprintf(b, sizeof b, "%-14s %.4g%s: ", n.setting, v * f, n.unit);
    std::string text = b;
    bool warn = false;
    const P* at = nullptr;
    for (const P& p : pts)
      if (same(p.v, v)) at = &p;
    if (at) {
      text += at->row ? "studied; " + verdict(*at->row) : "the study's reference";
      warn = at->row && field(*at->row, "error") == "1";
    } else if (pts.size() < 2 || v < pts.front().v || v > pts.back().v) {
      std::snprintf(b, sizeof b, "not studied (the study covers %.4g to %.4g%s)", pts.front().v * f,
                    pts.back().v * f, n.unit);
      text += b;
      warn = true;
    } else {
      std::size_t k = 1;
      while (k < pts.size() && pts[k].v < v) ++k;
      const P& lo = pts[k - 1];
      const P& hi = pts[k];
      const bool eLo = lo.row && field(*lo.row, "error") == "1";
      const bool eHi = hi.row && field(*hi.row, "error") == "1";
      std::snprintf(b, sizeof b, "between the studied %.4g and %.4g", lo.v * f, hi.v * f);
      text += b;
      if (eLo || eHi) {
        std::snprintf(b, sizeof b, "; the study measured a deviation above the noise floor at %.4g",
                      (eHi ? hi.v : lo.v) * f);
        text += b;
        warn = true;
      } else {
        text += ", both within the noise";
      }
    }
    out.push_back({text, warn});
  }
  // the optional effects: on (the reference) or off (a studied point)
  const bool rotOff = !here.rotation, rollOff = !here.rolling;
  const std::string off = rotOff ? "rotation" : rollOff ? "rolling" : "";
  if (off.empty()) {
    out.push_back({"effects        rotation and rolling on: the study's reference", false});
  } else {
    const std::vector<std::string>* row = nullptr;
    for (const auto& r : csv.rows)
      if (field(r, "setting") == "effects_off" && field(r, "value") == off) row = &r;
    if (row)
      out.push_back({"effects        " + off + " off: studied; " + verdict(*row), field(*row, "error") == "1"});
    else
      out.push_back({"effects        " + off + " off: not studied", true});
  }
  // the precision of the pair results: the study's reference's, or a studied point
  const std::string prec = pairResultPrecisionName(here.pairResults);
  const std::string refPrec = field(*ref, "pair_results");
  if (refPrec.empty()) {  // a study.csv from before the column: its precision is not known
    out.push_back({"pair_results   " + prec + ": the study does not record the precision it "
                   "ran in (docs/precision.md measures the two)", false});
  } else if (prec == refPrec) {
    out.push_back({"pair_results   " + prec + ": the study's reference", false});
  } else {
    const std::vector<std::string>* row = nullptr;
    for (const auto& r : csv.rows)  // the first: at the reference's step, where it ran there
      if (!row && field(r, "setting") == "pair_results" && field(r, "value") == prec) row = &r;
    if (row)
      out.push_back({"pair_results   " + prec + ": studied; " + verdict(*row),
                     field(*row, "error") == "1"});
    else
      out.push_back({"pair_results   " + prec + ": not studied", true});
  }
  return out;
}

}  // namespace dem
