#pragma once
// The accuracy study of the plate drag: what each numerical setting costs and how far it
// moves the measured forces. From a reference scene, one setting at a time is swept (the
// time step as a fraction of the contact time, k_n, the particle size, the Verlet skin, an
// optional effect switched off, the precision of the pair results); every point is one
// runPlateDrag in its own folder, so an interrupted study resumes and finished points are
// kept. The noise floor comes from repeats of the reference with other bed seeds: a
// deviation is called an error only when it exceeds `errorThreshold` times their sample
// standard deviation.
//
// Output folder of a study (docs/accuracy.md, docs/config.md "Accuracy study"):
//   <point>/          one plate drag (summary.json, drag.csv, ...) and point.json (its
//                     settings and the cost estimated before it ran)
//   study.csv         one row per finished point: settings, cost, measures, deviations
//   study.json        the reference, the noise spread of each measure, points missing
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dem/error.hpp"
#include "dem/studies/plate_drag.hpp"

namespace dem {

// The settings a study point may change, relative to the reference.
struct AccuracySettings {
  double dtFraction = 0.0;    // dt / shortest contact time
  double kn = 0.0;            // N/m, every pair row (k_t scaled with it: k_t/k_n kept)
  double sizeScale = 1.0;     // diameters x this, count / this^3 (same bed depth)
  double skinFraction = 0.0;  // Verlet skin / smallest diameter
  bool rolling = true, rotation = true;
  PairResultPrecision pairResults = PairResultPrecision::Single;  // the scene's, resolved
};

struct AccuracyPoint {
  std::string name;      // folder name: "reference_seed_1", "dt_fraction_0.05", ...
  // "reference", "dt_fraction", "kn", "size_scale", "skin_fraction", "effects_off",
  // "pair_results"
  std::string setting;
  std::string value;     // as written in the CSV: a number, "rolling" / "rotation", "double"
  uint64_t seed = 1;     // bed seed
  AccuracySettings s;
  bool reuseBed = false; // drags through the reference run's bed (dt, k_n, precision points)
};

struct AccuracyStudy {
  std::string file;             // the study YAML
  std::string scenePath;        // the base scene (relative paths: to the study file's folder)
  std::string outDir;           // relative to the current directory
  std::vector<uint64_t> noiseSeeds;  // reference repeats; the first is the reference run
  bool reuseBed = true;
  bool fields = false;          // keep the scene's field probe (costly; off by default)
  double errorThreshold = 2.0;  // in noise spreads
  PlateDragConfig base;         // the scene, its drag overridden by the study's drag: section
  AccuracySettings reference;
  std::vector<AccuracyPoint> points;  // noise repeats first, then the swept points
};

// Reads a study YAML (docs/config.md, "Accuracy study"): errors name file, line and key.
Result<AccuracyStudy> loadAccuracyStudy(const std::string& path);

// The scene of one point: the base scene with the point's settings and seed.
Result<PlateDragConfig> pointConfig(const AccuracyStudy& study, const AccuracyPoint& p);

// The folder of a point, and the reference run's (the first noise repeat).
std::string pointDir(const AccuracyStudy& study, const AccuracyPoint& p);
const AccuracyPoint& referencePoint(const AccuracyStudy& study);

// A rough cost of a point before it runs (particle-steps), for ordering; no calibration.
double pointCost(const AccuracyStudy& study, const AccuracyPoint& p);

// Runs one point in its folder: writes point.json (settings and the estimate: particles,
// steps, memory, projected wall time at the speed measured here), then the plate drag.
// A finished point is kept. The reference run must have finished for a point that reuses
// its bed.
Result<PlateDragResult> runAccuracyPoint(const AccuracyStudy& study, const AccuracyPoint& p,
                                         int threads, bool quiet);

// Reads every finished point, computes the noise spread and the deviations, and writes
// study.csv and study.json. Points not finished are listed in study.json ("missing").
//
// `keptCsv` (optional) is a study.csv kept from an earlier collect, e.g. in docs/, whose
// point folders are gone: a point without a folder takes its row from there (settings, cost
// and measures as measured then; column "source" says "kept"), and its deviations are
// computed again against this reference and noise floor. A kept row that dragged through the
// reference bed is used only if that bed is this reference run's (same particle count and
// phi_0): one measured on another bed is refused and listed in `refusedKept` with why, and
// the point counts as missing. A kept row whose setting, value or seed differ from the
// study's point of that name, or a file without the columns, is an error naming the file and
// the line.
struct AccuracySummary {
  int finished = 0;        // points with a row: from their folder or kept
  int kept = 0;            // of which kept
  std::vector<std::string> missing;
  std::vector<std::string> refusedKept;  // "point: why"
  int noiseRepeats = 0;
};
Result<AccuracySummary> collectAccuracyStudy(const AccuracyStudy& study,
                                             const std::string& keptCsv = "");

// Every point in this process, one after the other, then collectAccuracyStudy. (The
// command-line program runs each point in its own process instead, so that the peak memory
// of each point is its own.)
Result<AccuracySummary> runAccuracyStudy(const AccuracyStudy& study, int threads, bool quiet);

// Where a scene's settings sit on a study's results (study.csv): one line per setting, and
// warnings where the study measured a deviation above the noise floor at or next to the
// scene's value, or did not study it. Used by dem_plate_drag before every run.
struct AccuracyNote {
  std::string text;
  bool warning = false;
};
// `bed` is the scene's bed (bedSizes: a bed file's particles are read for it; the estimate
// carries them): its D50, and its smallest diameter and lightest particles where the scene
// gives its skin or step in absolute units.
Result<std::vector<AccuracyNote>> placeOnAccuracyStudy(const PlateDragConfig& scene,
                                                       const BedSizes& bed,
                                                       const std::string& studyCsv);

// Which of several studies (study.csv files) speaks for a scene: the one made on a scene of
// the same name; else the one whose reference bed is nearest in particle count (by ratio;
// `particles` is the scene's, from its estimate, 0 when not known, which picks the first
// readable study); files that are not readable studies are skipped. An error only when none
// is readable. `why` says why the choice fell where it did, for the user.
struct StudyChoice {
  std::string path;
  std::string why;
};
Result<StudyChoice> chooseAccuracyStudy(const std::string& sceneName, int64_t particles,
                                        const std::vector<std::string>& studyCsvs);

}  // namespace dem
