#pragma once
// The field analysis as an Effect (effect.hpp): sampled at its own rate during a run, only
// when a scene asks for it. A scene without it constructs nothing and runs no code of it;
// with it, a step that is not a sample costs one integer comparison (see docs/fields.md for
// measured costs).
//
// At each sample (every round(1 / (rate dt)) steps from the first one, which is the first
// step ending at or after spec.startTime) the probe evaluates, on a line along x at
// (y = plate centre, z = mid plate depth): |u|/V, gamma_dot (Eq. 11), the coarse-grained phi,
// phi_local (R = 4 D50) and Delta_phi = phi_local - phi_local(first sample); it detects the
// shear band on that line in the plate frame (shear_band.hpp) and, for samples with X in the
// averaging window, adds the profile to the plate-frame average (the paper's Fig. 14). Every
// sectionEvery-th sample (and the first) it also writes the vertical section y = plate
// centre and the horizontal section z = mid plate depth (CSV and .vti). The grids are fixed
// in the laboratory frame, so Delta_phi compares the same points in space.
//
// Files in the output folder (created if missing):
//   fields.json            grid, kernel, D50, plate geometry, surface; with costs after finish
//   centreline.csv         t_s, X_m, x_m, xi_m, speed_over_V, gamma_dot_per_s, phi_cg,
//                          phi_local, delta_phi: one row per point per sample (space-time)
//   bands.csv              t_s, X_m and the band of each sample (shear_band.hpp)
//   frames.csv             index, t_s, X_m, plate box (m), one row per section frame
//   xz_NNNN.csv / .vti, xy_NNNN.csv / .vti, sections_xz.pvd, sections_xy.pvd
//   window_profile.csv     xi_m and the window means (finish)
//   shear_band.json        the band of the window-averaged profile and the per-sample stats
//
// The probe changes nothing the physics sees. Its state (schedule, reference fields, window
// sums, bands, how much of centreline.csv was written) travels in World checkpoints; on a
// resume centreline.csv is cut back to its length at the checkpoint.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "analysis/fields.hpp"
#include "analysis/shear_band.hpp"
#include "dem/effect.hpp"
#include "dem/error.hpp"
#include "dem/math.hpp"

namespace dem {

class ToolEffect;
class WorldCore;

class FieldProbe : public Effect {
 public:
  FieldProbe(FieldSpec spec, std::string dir);
  ~FieldProbe() override;

  std::string name() const override { return "fields"; }
  uint32_t phases() const override { return kPhaseEndOfStep; }
  void endOfStep(StepContext& ctx) override;
  // only at its first sample and at its sampling steps (endOfStep's schedule)
  bool touchesParticlesAt(const StepContext& ctx, const StepEnd& end) const override;
  std::string saveState() const override;
  bool restoreState(const std::string& bytes) override;

  // After the last step: bands.csv, window_profile.csv, shear_band.json and fields.json with
  // the costs. Returns the first error of the run (endOfStep cannot return one).
  Status finish();
  const Status& status() const { return error_; }

  const FieldSpec& spec() const { return spec_; }
  int samples() const { return samples_; }
  int frames() const { return int(frames_.size()); }
  int64_t stepsPerSample() const { return every_; }
  double d50() const { return d50_; }
  // the band of each sample, and of the window-averaged profile (valid after finish)
  const std::vector<BandSample>& bands() const { return bands_; }
  const ShearBand& windowBand() const { return windowBand_; }
  BandStats windowStats() const;
  const PlateFrameAverage& windowAverage() const { return avg_; }
  // wall-clock seconds spent sampling in this process, and the samples that took them
  double sampleSeconds() const { return seconds_; }

  // Plate-frame profile columns of windowAverage().
  enum Column { kSpeed = 0, kGammaDot, kPhiLocal, kDeltaPhi, kPhiCg, kColumns };

 private:
  struct Frame {
    int index = 0;
    double t = 0.0, X = 0.0;
    double plateLo[3] = {0, 0, 0}, plateHi[3] = {0, 0, 0};
  };
  struct Plate {
    bool present = false;
    Aabb box;      // world bounds now
    double X = 0;  // m, displacement of the tool frame along x since it was added
  };
  void start(WorldCore& core);
  void sample(WorldCore& core, bool first);
  Plate plate(WorldCore& core);
  void setupGrids();
  Status writeMeta(bool withCosts) const;
  Status appendCentreline(const std::string& rows);
  void fail(const std::string& what);

  FieldSpec spec_;
  std::string dir_;
  Status error_;
  bool dead_ = false;
  ToolEffect* tool_ = nullptr;
  // schedule (checkpointed)
  bool started_ = false;
  int64_t firstStep_ = 0, nextStep_ = 0, every_ = 1;
  int samples_ = 0;
  // geometry (checkpointed)
  double d50_ = 0.0, surface_ = 0.0, y0_ = 0.0, z0_ = 0.0, tipZ_ = 0.0, V_ = 1.0;
  Aabb region_;
  CgParams prm_;
  SectionSpec line_, xz_, xy_;
  // reference phi_local at the first sample, and the records (checkpointed)
  std::vector<double> refLine_, refXZ_, refXY_;
  std::vector<BandSample> bands_;
  std::vector<Frame> frames_;
  PlateFrameAverage avg_;
  ShearBand windowBand_;
  uint64_t centrelineBytes_ = 0;
  bool reopen_ = false;  // restored: centreline.csv is cut back and reopened for append
  std::FILE* csv_ = nullptr;
  double seconds_ = 0.0;
  int timedSamples_ = 0;
};

// The probe, checked: an Error for a bad spec or an output folder that cannot be made.
// Register it with World::addEffect (keep the raw pointer to call finish()):
//   auto probe = makeFieldProbe(spec, outDir + "/fields");
//   FieldProbe* fp = probe->get();  world.addEffect(std::move(*probe));
Result<std::unique_ptr<FieldProbe>> makeFieldProbe(const FieldSpec& spec, const std::string& dir);

}  // namespace dem
