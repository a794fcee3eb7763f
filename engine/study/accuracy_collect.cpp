// Collecting an accuracy study (dem/studies/accuracy_study.hpp): every finished point, and the
// kept rows of points whose folders are gone, into study.csv and study.json, with the noise
// floor of the reference repeats and each point's deviations against it.
#include "dem/studies/accuracy_study.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <sstream>

#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "study/accuracy_settings.hpp"
#include "study/study_csv.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {

double sampleStd(const std::vector<double>& v) {
  if (v.size() < 2) return std::nan("");
  double m = 0.0;
  for (double x : v) m += x;
  m /= double(v.size());
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1));
}

// The measures compared between points: summary.json key, and whether its deviation is
// reported relative (%) or absolute (phi_f is a fraction already).
struct Measure {
  const char* key;
  bool relative;
};
constexpr Measure kMeasures[] = {{"mean_drag_N", true},
                                 {"sigma_drag_N", true},
                                 {"fmax_over_f10", true},
                                 {"phi_f", false}};

// phi_f of a summary: the mean over its x ranges
double phiFMean(const std::string& summary, std::size_t ranges) {
  double s = 0.0;
  for (std::size_t k = 0; k < ranges; ++k) s += io::jsonNumber(summary, "phi_f_" + std::to_string(k));
  return ranges ? s / double(ranges) : std::nan("");
}

double measureOf(const std::string& summary, const Measure& m, std::size_t ranges) {
  if (std::string(m.key) == "phi_f") return phiFMean(summary, ranges);
  return io::jsonNumber(summary, m.key, std::nan(""));
}

std::string num(double v) {
  if (!std::isfinite(v)) return "";
  char b[40];
  std::snprintf(b, sizeof b, "%.8g", v);
  return b;
}

// A study.csv kept from an earlier collect (collectAccuracyStudy's keptCsv), read whole; each
// row remembers its line for the errors.
struct KeptTable {
  std::string path;
  Csv csv;
  std::vector<int> line;  // file line of each row
  const std::vector<std::string>* row(const std::string& point) const {
    const int c = csv.col("point");
    for (const auto& r : csv.rows)
      if (r[std::size_t(c)] == point) return &r;
    return nullptr;
  }
  int lineOf(const std::vector<std::string>* r) const {
    return line[std::size_t(r - csv.rows.data())];
  }
  const std::string& cell(const std::vector<std::string>& r, const std::string& name) const {
    return r[std::size_t(csv.col(name))];
  }
};

Result<KeptTable> readKeptTable(const std::string& path, const std::vector<std::string>& need) {
  KeptTable t;
  t.path = path;
  std::ifstream in(path);
  std::string text;
  if (!in) return Error{path + ": cannot read the kept study table"};
  if (!std::getline(in, text)) return Error{path + ": empty; expected the header of a study.csv"};
  t.csv.header = splitCsv(text);
  for (const std::string& n : need)
    if (t.csv.col(n) < 0)
      return Error{path + ":1: no column '" + n + "'; expected the header of a study.csv"};
  for (int ln = 2; std::getline(in, text); ++ln) {
    if (text.empty() || text == "\r") continue;
    std::vector<std::string> r = splitCsv(text);
    if (r.size() != t.csv.header.size())
      return Error{path + ":" + std::to_string(ln) + ": " + std::to_string(r.size()) +
                   " fields, where the header has " + std::to_string(t.csv.header.size())};
    if (t.row(r[std::size_t(t.csv.col("point"))]))
      return Error{path + ":" + std::to_string(ln) + ": point '" + r[std::size_t(t.csv.col("point"))] +
                   "' a second time"};
    t.csv.rows.push_back(std::move(r));
    t.line.push_back(ln);
  }
  return t;
}

}  // namespace

Result<AccuracySummary> collectAccuracyStudy(const AccuracyStudy& study, const std::string& keptCsv) {
  AccuracySummary out;
  const std::size_t ranges = study.base.drag.phiRanges.size();
  constexpr int nm = int(std::size(kMeasures));
  // the columns before the deviations: a kept row gives them as it was measured
  std::string leadHeader =
      "point,scene,setting,value,seed,is_reference,bed_reused,dt_fraction,dt_s,kn_N_per_m,"
      "size_scale,d50_m,skin_fraction,rolling,rotation,pair_results,particles,steps,wall_s,"
      "drag_wall_s,"
      "bed_wall_s,estimated_s,wall_over_estimate,particle_steps_per_s,particle_steps_per_cpu_s,"
      "threads,calibration_block,engine_version,bed_engine_version,peak_memory_bytes,"
      "estimated_memory_bytes,max_overlap_over_d,phi0,Z,mean_drag_N,sigma_drag_N,"
      "fmax_over_f10,phi_f";
  for (std::size_t k = 0; k < ranges; ++k) leadHeader += ",phi_f_" + std::to_string(k);
  const std::vector<std::string> lead = splitCsv(leadHeader);

  std::optional<KeptTable> kept;
  if (!keptCsv.empty()) {
    // pair_results came later: a kept table without it gives the column empty (not known)
    std::vector<std::string> need;
    for (const std::string& c : lead)
      if (c != "pair_results") need.push_back(c);
    auto t = readKeptTable(keptCsv, need);
    if (!t) return t.error();
    kept = std::move(*t);
  }
  struct Row {
    const AccuracyPoint* p;
    std::string summary, point;                     // from the point's folder, or
    const std::vector<std::string>* kept = nullptr;  // its kept row
  };
  auto keptNumber = [&](const Row& r, const std::string& name) {
    const std::string& c = kept->cell(*r.kept, name);
    return c.empty() ? std::nan("") : std::strtod(c.c_str(), nullptr);
  };
  // a measure as study.csv gives it (8 digits), for a point's own run as for a kept row: the
  // deviations and the spread are the same whether a point was run here or kept, and a kept
  // point equal to the reference to the printed digit deviates by exactly zero
  auto measure = [&](const Row& r, int k) {
    if (r.kept) return keptNumber(r, kMeasures[k].key);
    const std::string text = num(measureOf(r.summary, kMeasures[k], ranges));
    return text.empty() ? std::nan("") : std::strtod(text.c_str(), nullptr);
  };
  std::vector<Row> rows;
  for (const AccuracyPoint& p : study.points) {
    const fs::path dir = pointDir(study, p);
    auto s = io::readFile((dir / "summary.json").string());
    auto j = io::readFile((dir / "point.json").string());
    if (s && j && fs::exists(dir / "summary.json")) {
      rows.push_back({&p, *s, *j});
      continue;
    }
    const std::vector<std::string>* k = kept ? kept->row(p.name) : nullptr;
    if (!k) {
      out.missing.push_back(p.name);
      continue;
    }
    // the kept row must be this study's point, not another one under the same name
    const std::string where = kept->path + ":" + std::to_string(kept->lineOf(k));
    const std::string seed = std::to_string(p.seed);
    if (kept->cell(*k, "setting") != p.setting || kept->cell(*k, "value") != p.value ||
        kept->cell(*k, "seed") != seed)
      return Error{where + ": point '" + p.name + "' has setting " + kept->cell(*k, "setting") +
                   " = " + kept->cell(*k, "value") + ", seed " + kept->cell(*k, "seed") +
                   "; the study's has " + p.setting + " = " + p.value + ", seed " + seed};
    rows.push_back({&p, "", "", k});
  }
  // the reference run, and its bed: a kept row that dragged through the reference bed must
  // have dragged through this one
  const Row* ref = nullptr;
  for (const Row& r : rows)
    if (r.p == &referencePoint(study)) ref = &r;
  std::string refParticles, refPhi0;
  if (ref) {
    refParticles = ref->kept ? kept->cell(*ref->kept, "particles") : [&] {
      std::string v;
      return io::jsonValue(ref->summary, "particles", v) ? v : std::string();
    }();
    refPhi0 = ref->kept ? kept->cell(*ref->kept, "phi0") : num(io::jsonNumber(ref->summary, "phi0"));
  }
  for (std::size_t i = 0; i < rows.size();) {
    const Row& r = rows[i];
    if (!r.kept || !r.p->reuseBed || &r == ref) {
      ++i;
      continue;
    }
    const std::string particles = kept->cell(*r.kept, "particles"), phi0 = kept->cell(*r.kept, "phi0");
    if (ref && particles == refParticles && phi0 == refPhi0) {
      ++i;
      continue;
    }
    out.refusedKept.push_back(
        r.p->name + ": " +
        (ref ? "dragged through another reference bed (" + particles + " particles, phi_0 " + phi0 +
                   "; this reference's has " + refParticles + ", " + refPhi0 + ")"
             : std::string("drags through the reference bed, and there is no reference run")));
    out.missing.push_back(r.p->name);
    rows.erase(rows.begin() + std::ptrdiff_t(i));
    ref = nullptr;  // the vector moved: find it again
    for (const Row& q : rows)
      if (q.p == &referencePoint(study)) ref = &q;
  }
  out.finished = int(rows.size());
  for (const Row& r : rows) out.kept += r.kept ? 1 : 0;
  // the noise floor: the sample standard deviation of each measure over the repeats
  std::vector<double> noise[nm];
  for (const Row& r : rows) {
    if (r.p->setting != "reference") continue;
    for (int k = 0; k < nm; ++k) noise[k].push_back(measure(r, k));
  }
  out.noiseRepeats = int(noise[0].size());
  double spread[nm], refValue[nm];
  for (int k = 0; k < nm; ++k) {
    spread[k] = sampleStd(noise[k]);
    refValue[k] = ref ? measure(*ref, k) : std::nan("");
  }
  // study.csv
  std::ostringstream csv;
  csv << leadHeader;
  for (const Measure& m : kMeasures)
    csv << ",dev_" << m.key << ",rel_dev_" << m.key << ",z_" << m.key;
  csv << ",error,worst_measure,worst_z,source\n";
  for (const Row& r : rows) {
    if (r.kept) {
      for (std::size_t c = 0; c < lead.size(); ++c) {
        if (c) csv << ',';
        // the reference is this study's: a kept reference repeat may not be it any more
        if (lead[c] == "is_reference") csv << (r.p == &referencePoint(study) ? 1 : 0);
        else if (kept->csv.col(lead[c]) >= 0) csv << kept->cell(*r.kept, lead[c]);
      }
    } else {
      const std::string& s = r.summary;
      const std::string& j = r.point;
      auto js = [&](const std::string& text, const char* key) {
        std::string v;
        return io::jsonValue(text, key, v) ? v : std::string();
      };
      const double est = io::jsonNumber(j, "estimated_wall_s"), wall = io::jsonNumber(s, "wall_time_s");
      csv << r.p->name << ',' << study.base.scene.model->name << ',' << r.p->setting << ',' << r.p->value
          << ',' << r.p->seed << ',' << (r.p == &referencePoint(study) ? 1 : 0) << ','
          << (r.p->reuseBed ? 1 : 0) << ',' << num(r.p->s.dtFraction) << ','
          << num(io::jsonNumber(s, "dt_s")) << ',' << num(r.p->s.kn) << ',' << num(r.p->s.sizeScale)
          << ',' << num(io::jsonNumber(j, "d50_m")) << ',' << num(r.p->s.skinFraction) << ','
          << (js(j, "rolling") == "true" ? 1 : 0) << ',' << (js(j, "rotation") == "true" ? 1 : 0)
          << ',' << js(j, "pair_results") << ',' << js(s, "particles") << ',' << js(s, "steps")
          << ',' << num(wall) << ','
          << num(io::jsonNumber(s, "drag_wall_time_s")) << ','
          << num(io::jsonNumber(s, "bed_wall_time_s")) << ',' << num(est) << ','
          << num(est > 0.0 ? wall / est : std::nan("")) << ','
          << num(io::jsonNumber(s, "particle_steps_per_s")) << ','
          << num(io::jsonNumber(s, "particle_steps_per_cpu_s", std::nan(""))) << ','
          << num(io::jsonNumber(s, "threads", std::nan(""))) << ','
          // points estimated before the block had a name were timed on the moving lattice
          << (js(j, "calibration_block").empty() ? std::string("moving_fcc") : js(j, "calibration_block"))
          // the builds that ran the point and prepared its bed ("" for points run before
          // builds were recorded)
          << ',' << js(s, "engine_version") << ',' << js(s, "bed_engine_version")
          << ',' << num(io::jsonNumber(s, "peak_memory_bytes")) << ','
          << num(io::jsonNumber(j, "estimated_memory_bytes")) << ','
          << num(io::jsonNumber(s, "max_overlap_over_d")) << ',' << num(io::jsonNumber(s, "phi0"))
          << ',' << num(io::jsonNumber(s, "Z"));
      for (int k = 0; k < nm; ++k) csv << ',' << num(measure(r, k));
      for (std::size_t k = 0; k < ranges; ++k)
        csv << ',' << num(io::jsonNumber(s, "phi_f_" + std::to_string(k), std::nan("")));
    }
    // deviations from the reference run, in the measure's unit, relative, and in noise spreads
    bool error = false;
    int worst = -1;
    double worstZ = -1.0;
    for (int k = 0; k < nm; ++k) {
      const double dev = measure(r, k) - refValue[k];
      const double rel = kMeasures[k].relative && refValue[k] != 0.0 ? dev / std::fabs(refValue[k]) : std::nan("");
      const double z = spread[k] > 0.0 ? std::fabs(dev) / spread[k] : std::nan("");
      csv << ',' << num(dev) << ',' << num(rel) << ',' << num(z);
      if (std::isfinite(z) && z > worstZ) {
        worstZ = z;
        worst = k;
      }
      error |= std::isfinite(z) && z > study.errorThreshold;
    }
    const bool noisePoint = r.p->setting == "reference";
    csv << ',' << (noisePoint ? std::string() : std::string(error ? "1" : "0")) << ','
        << (worst >= 0 ? kMeasures[worst].key : "") << ',' << num(worstZ >= 0 ? worstZ : std::nan(""))
        << ',' << (r.kept ? "kept" : "run") << '\n';
  }
  std::error_code ec;
  fs::create_directories(study.outDir, ec);
  if (Status s = io::writeFileAtomic((fs::path(study.outDir) / "study.csv").string(), csv.str()); !s)
    return s.error();
  // study.json: the reference, the noise floor, what is missing
  io::JsonWriter j;
  j.string("study_file", study.file);
  j.string("scene_file", study.scenePath);
  j.string("scene", study.base.scene.model->name);
  j.string("reference_point", referencePoint(study).name);
  j.integer("noise_repeats", out.noiseRepeats);
  std::vector<double> seeds;
  for (uint64_t s : study.noiseSeeds) seeds.push_back(double(s));
  j.numbers("noise_seeds", seeds);
  j.number("error_threshold_spreads", study.errorThreshold);
  j.boolean("reuse_bed", study.reuseBed);
  j.number("reference_dt_fraction", study.reference.dtFraction);
  j.number("reference_kn_N_per_m", study.reference.kn);
  j.number("reference_d50_m", study.base.scene.bed.falling.sizes.median());
  j.number("reference_skin_fraction", study.reference.skinFraction);
  j.boolean("reference_rolling", study.reference.rolling);
  j.boolean("reference_rotation", study.reference.rotation);
  j.string("reference_pair_results", pairResultPrecisionName(study.reference.pairResults));
  j.number("largest_stable_dt_fraction", [&] {
    const TimeStepLimits lim = limitsOf(study.base.scene);
    return lim.valid ? lim.stableLimit / lim.contactTime : std::nan("");
  }());
  j.number("drag_distance_m", study.base.drag.distance);
  j.numbers("steady_window_m", {study.base.drag.steadyFrom, study.base.drag.steadyTo});
  j.number("yield_distance_m", study.base.drag.yieldDistance);
  std::vector<double> rr;
  for (const auto& r : study.base.drag.phiRanges) rr.insert(rr.end(), {r[0], r[1]});
  j.numbers("phi_f_ranges_m", rr);
  for (int k = 0; k < nm; ++k) {
    j.number(("reference_" + std::string(kMeasures[k].key)).c_str(), refValue[k]);
    j.number(("noise_spread_" + std::string(kMeasures[k].key)).c_str(), spread[k]);
  }
  j.integer("points", int64_t(study.points.size()));
  j.integer("finished", out.finished);
  std::string missing;
  for (const std::string& m : out.missing) missing += (missing.empty() ? "" : " ") + m;
  j.string("missing", missing);
  j.string("kept_from", keptCsv);
  j.integer("kept", out.kept);
  std::string keptPoints, refused;
  for (const Row& r : rows)
    if (r.kept) keptPoints += (keptPoints.empty() ? "" : " ") + r.p->name;
  for (const std::string& m : out.refusedKept) refused += (refused.empty() ? "" : "; ") + m;
  j.string("kept_points", keptPoints);
  j.string("refused_kept", refused);
  if (Status s = io::writeFileAtomic((fs::path(study.outDir) / "study.json").string(), j.text()); !s)
    return s.error();
  return out;
}

}  // namespace dem
