#include "analysis/fields_probe.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <system_error>

#include "core/bytes.hpp"
#include "dem/packing.hpp"
#include "io/binary_io.hpp"
#include "io/json.hpp"
#include "output/vtu_writer.hpp"
#include "tool/tool_effect.hpp"
#include "world/world_core.hpp"

namespace dem {

namespace fs = std::filesystem;

namespace {

constexpr uint32_t kStateVersion = 1;
using Clock = std::chrono::steady_clock;

const char* kCentrelineHeader =
    "t_s,X_m,x_m,xi_m,speed_over_V,gamma_dot_per_s,phi_cg,phi_local,delta_phi\n";

bool nonEmpty(const Aabb& b) { return (b.hi.array() > b.lo.array()).all(); }

std::string frameName(const char* plane, int index, const char* ext) {
  char b[64];
  std::snprintf(b, sizeof b, "%s_%04d.%s", plane, index, ext);
  return b;
}

}  // namespace

Status validateFieldSpec(const FieldSpec& s) {
  auto bad = [](const std::string& m) { return Status(Error{"fields: " + m}); };
  if (!(s.rate > 0.0)) return bad("rate must be > 0 Hz");
  if (s.sectionEvery < 0) return bad("section_every must be >= 0");
  if (!(s.spacing > 0.0)) return bad("spacing must be > 0 (in D50)");
  if (!(s.width > 0.0)) return bad("kernel width must be > 0 (in D50)");
  if (!(s.phiRadius >= 0.0)) return bad("phi_radius must be >= 0 (in D50)");
  if (!(s.d50 >= 0.0)) return bad("d50 must be >= 0 m");
  if (!(s.speed >= 0.0)) return bad("speed must be >= 0 m/s");
  if (!(s.flowThreshold > 0.0)) return bad("flow_threshold must be > 0");
  if (!(s.bandFrom >= 0.0)) return bad("band_from must be >= 0 (in D50)");
  if (s.region.size().squaredNorm() > 0.0 && !nonEmpty(s.region))
    return bad("region: hi must exceed lo on every axis");
  return {};
}

Result<std::unique_ptr<FieldProbe>> makeFieldProbe(const FieldSpec& spec, const std::string& dir) {
  if (Status s = validateFieldSpec(spec); !s) return s.error();
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    return Error{dir + ": cannot create the fields output folder (" + ec.message() + ")"};
  return std::make_unique<FieldProbe>(spec, dir);
}

FieldProbe::FieldProbe(FieldSpec spec, std::string dir) : spec_(std::move(spec)), dir_(std::move(dir)) {}

FieldProbe::~FieldProbe() {
  if (csv_) std::fclose(csv_);
}

void FieldProbe::fail(const std::string& what) {
  if (error_) error_ = Error{"fields: " + what};
  dead_ = true;
}

// --- schedule ------------------------------------------------------------------------------

void FieldProbe::endOfStep(StepContext& ctx) {
  WorldCore& core = coreOf(ctx);
  if (dead_) return;
  if (!started_) {
    if (core.time < spec_.startTime - 0.5 * core.dt) return;
    start(core);
    return;
  }
  if (core.step < nextStep_) return;
  nextStep_ += every_;
  sample(core, false);
}

bool FieldProbe::touchesParticlesAt(const StepContext& ctx, const StepEnd& end) const {
  const WorldCore& core = coreOf(ctx);
  if (dead_) return false;
  if (!started_) return end.time >= spec_.startTime - 0.5 * core.dt;
  return end.step >= nextStep_;
}

FieldProbe::Plate FieldProbe::plate(WorldCore& core) {
  Plate p;
  if (spec_.tool.empty()) return p;
  if (!tool_)
    for (const auto& e : core.effects())
      if (auto* t = dynamic_cast<ToolEffect*>(e.get()); t && t->spec().name == spec_.tool) tool_ = t;
  if (!tool_) {
    fail("tool '" + spec_.tool + "' is not in the world (add the tool before the probe)");
    return p;
  }
  // world bounds of the mesh box at the tool's pose now (beginStep moved it to this step's end)
  const ToolPose& q = tool_->pose();
  const Aabb& b = tool_->mesh().bounds;
  const Mat3 R = q.orientation.toRotationMatrix();
  p.box.lo = Vec3::Constant(INFINITY);
  p.box.hi = Vec3::Constant(-INFINITY);
  for (int k = 0; k < 8; ++k) {
    const Vec3 c(k & 1 ? b.hi.x() : b.lo.x(), k & 2 ? b.hi.y() : b.lo.y(), k & 4 ? b.hi.z() : b.lo.z());
    const Vec3 w = q.position + R * c;
    p.box.lo = p.box.lo.cwiseMin(w);
    p.box.hi = p.box.hi.cwiseMax(w);
  }
  p.X = q.position.x() - tool_->spec().position.x();
  p.present = true;
  return p;
}

void FieldProbe::setupGrids() {
  const double h = spec_.spacing * d50_;
  prm_.kernel = spec_.kernel;
  prm_.width = spec_.width * d50_;
  prm_.phiRadius = spec_.phiRadius * d50_;
  auto make = [&](SectionSpec::Plane pl, double level, double a0, double a1, double b0, double b1) {
    SectionSpec s;
    s.plane = pl;
    s.level = level;
    s.lo[0] = a0; s.hi[0] = a1;
    s.lo[1] = b0; s.hi[1] = b1;
    s.spacing = h;
    return s;
  };
  const Aabb& r = region_;
  line_ = make(SectionSpec::Plane::XZ, y0_, r.lo.x(), r.hi.x(), z0_, z0_);
  xz_ = make(SectionSpec::Plane::XZ, y0_, r.lo.x(), r.hi.x(), r.lo.z(), r.hi.z());
  xy_ = make(SectionSpec::Plane::XY, z0_, r.lo.x(), r.hi.x(), r.lo.y(), r.hi.y());
  if (spec_.windowTo >= spec_.windowFrom) {
    const double L = r.hi.x() - r.lo.x();
    avg_ = PlateFrameAverage(line_.step(0), -L, L, kColumns);
  }
}

void FieldProbe::start(WorldCore& core) {
  const ParticleState& p = core.particles;
  d50_ = spec_.d50 > 0.0 ? spec_.d50 : medianDiameter(p);
  if (!(d50_ > 0.0)) return fail("no particles to take D50 from at the first sample");
  const Plate pl = plate(core);
  if (dead_) return;
  // the grids' extent: as asked, else the container, else the particles
  if (nonEmpty(spec_.region)) {
    region_ = spec_.region;
  } else if (nonEmpty(core.model().container)) {
    region_ = core.model().container;
  } else {
    region_.lo = Vec3::Constant(INFINITY);
    region_.hi = Vec3::Constant(-INFINITY);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3 c(p.x[i], p.y[i], p.z[i]);
      region_.lo = region_.lo.cwiseMin(c - Vec3::Constant(p.radius[i]));
      region_.hi = region_.hi.cwiseMax(c + Vec3::Constant(p.radius[i]));
    }
  }
  // the free surface: mean top of columns 2 D50 wide, leaving out the plate's columns
  if (std::isfinite(spec_.surface)) {
    surface_ = spec_.surface;
  } else {
    const int nx = std::max(1, int((region_.hi.x() - region_.lo.x()) / (2.0 * d50_)));
    const int ny = std::max(1, int((region_.hi.y() - region_.lo.y()) / (2.0 * d50_)));
    const SurfaceMap m = measureSurface(p, region_, nx, ny);
    double s = 0.0;
    int n = 0;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double cx = m.lo[0] + (i + 0.5) * (m.hi[0] - m.lo[0]) / nx;
        const double cy = m.lo[1] + (j + 0.5) * (m.hi[1] - m.lo[1]) / ny;
        if (pl.present && cx > pl.box.lo.x() - d50_ && cx < pl.box.hi.x() + d50_ &&
            cy > pl.box.lo.y() - d50_ && cy < pl.box.hi.y() + d50_)
          continue;
        const double h = m.height[std::size_t(j) * nx + i];
        if (h <= region_.lo.z()) continue;  // an empty column
        s += h;
        ++n;
      }
    surface_ = n ? s / n : region_.hi.z();
  }
  y0_ = std::isfinite(spec_.sectionY) ? spec_.sectionY
        : pl.present                  ? 0.5 * (pl.box.lo.y() + pl.box.hi.y())
                                      : 0.5 * (region_.lo.y() + region_.hi.y());
  tipZ_ = pl.present ? pl.box.lo.z() : region_.lo.z();
  z0_ = std::isfinite(spec_.sectionZ) ? spec_.sectionZ : 0.5 * (tipZ_ + surface_);
  V_ = spec_.speed > 0.0 ? spec_.speed : 1.0;
  setupGrids();
  every_ = std::max<int64_t>(1, std::llround(1.0 / (spec_.rate * core.dt)));
  firstStep_ = core.step;
  nextStep_ = firstStep_ + every_;
  started_ = true;
  sample(core, true);
  if (Status s = writeMeta(false); !s) fail(s.error().message);
}

// --- one sample ----------------------------------------------------------------------------

Status FieldProbe::appendCentreline(const std::string& rows) {
  if (!csv_) {
    const std::string path = dir_ + "/centreline.csv";
    csv_ = std::fopen(path.c_str(), reopen_ ? "ab" : "wb");
    if (!csv_) return Error{path + ": cannot open for writing"};
    if (!reopen_) {
      std::fputs(kCentrelineHeader, csv_);
      centrelineBytes_ = std::string(kCentrelineHeader).size();
    }
  }
  if (std::fwrite(rows.data(), 1, rows.size(), csv_) != rows.size())
    return Error{dir_ + "/centreline.csv: write failed (disk full?)"};
  centrelineBytes_ += rows.size();
  return {};
}

void FieldProbe::sample(WorldCore& core, bool first) {
  const auto t0 = Clock::now();
  const Plate pl = plate(core);
  if (dead_) return;
  const double t = core.time, X = pl.present ? pl.X : 0.0;
  const double front = pl.present ? pl.box.hi.x() : 0.0;
  const bool frame = first || (spec_.sectionEvery > 0 && samples_ % spec_.sectionEvery == 0);
  const ParticleState& p = core.particles;

  // the centreline at mid plate depth
  const SectionFields L = computeSection(FieldSampler(p, line_.bounds(), prm_), line_);
  const std::size_t n = L.size();
  if (first) refLine_ = L.phiLocal;
  std::vector<double> xi(n), speed(n), dphi(n);
  std::string rows;
  rows.reserve(n * 110);
  char b[400];
  for (std::size_t k = 0; k < n; ++k) {
    const double x = line_.point(int(k), 0).x();
    xi[k] = x - front;
    speed[k] = std::sqrt(L.ux[k] * L.ux[k] + L.uy[k] * L.uy[k] + L.uz[k] * L.uz[k]) / V_;
    dphi[k] = k < refLine_.size() ? L.phiLocal[k] - refLine_[k] : kNaN;
    const int m = std::snprintf(b, sizeof b, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                                t, X, x, xi[k], speed[k], L.gammaDot[k], L.phi[k], L.phiLocal[k],
                                dphi[k]);
    rows.append(b, std::size_t(m));
  }
  if (Status s = appendCentreline(rows); !s) return fail(s.error().message);

  // the band of this sample, and the plate-frame window average
  BandSearch bs;
  bs.from = spec_.bandFrom * d50_;
  bs.d50 = d50_;
  bs.flowThreshold = spec_.flowThreshold;
  bands_.push_back({t, X, detectShearBand(xi, L.gammaDot, L.phiLocal, speed, bs)});
  if (spec_.windowTo >= spec_.windowFrom && X >= spec_.windowFrom && X <= spec_.windowTo)
    avg_.add(xi, {&speed, &L.gammaDot, &L.phiLocal, &dphi, &L.phi});

  // the two sections, CSV and .vti, listed in frames.csv and the .pvd collections
  if (frame) {
    const int index = int(frames_.size());
    Frame fr;
    fr.index = index;
    fr.t = t;
    fr.X = X;
    for (int a = 0; a < 3; ++a) {
      fr.plateLo[a] = pl.present ? pl.box.lo[a] : 0.0;
      fr.plateHi[a] = pl.present ? pl.box.hi[a] : 0.0;
    }
    const Mat3 Rt = pl.present ? Mat3(tool_->pose().orientation.toRotationMatrix().transpose())
                               : Mat3::Identity();
    const Vec3 pos = pl.present ? tool_->pose().position : Vec3::Zero();
    struct Sec {
      const SectionSpec* spec;
      std::vector<double>* ref;
      const char* tag;
    };
    for (const Sec& s : {Sec{&xz_, &refXZ_, "xz"}, Sec{&xy_, &refXY_, "xy"}}) {
      const SectionFields F = computeSection(FieldSampler(p, s.spec->bounds(), prm_), *s.spec);
      if (first) *s.ref = F.phiLocal;
      SectionExtras ex;
      ex.speedScale = V_;
      ex.deltaPhi.resize(F.size());
      ex.insideTool.assign(F.size(), 0);
      const std::vector<Vec3> pts = s.spec->points();
      for (std::size_t k = 0; k < F.size(); ++k) {
        ex.deltaPhi[k] = k < s.ref->size() ? F.phiLocal[k] - (*s.ref)[k] : kNaN;
        if (pl.present) {
          const Vec3 q = Rt * (pts[k] - pos);
          ex.insideTool[k] = tool_->mesh().bounds.contains(q) ? 1 : 0;
        }
      }
      Status w1 = io::writeFileAtomic(dir_ + "/" + frameName(s.tag, index, "csv"), sectionCsv(F, ex));
      Status w2 = io::writeFileAtomic(dir_ + "/" + frameName(s.tag, index, "vti"), sectionVti(F, ex));
      if (!w1) return fail(w1.error().message);
      if (!w2) return fail(w2.error().message);
    }
    frames_.push_back(fr);
    std::string fc = "index,t_s,X_m,plate_x_lo_m,plate_x_hi_m,plate_y_lo_m,plate_y_hi_m,plate_z_lo_m,plate_z_hi_m\n";
    std::vector<output::PvdEntry> exz, exy;
    for (const Frame& f : frames_) {
      const int m = std::snprintf(b, sizeof b, "%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", f.index,
                                  f.t, f.X, f.plateLo[0], f.plateHi[0], f.plateLo[1], f.plateHi[1],
                                  f.plateLo[2], f.plateHi[2]);
      fc.append(b, std::size_t(m));
      exz.push_back({f.t, frameName("xz", f.index, "vti")});
      exy.push_back({f.t, frameName("xy", f.index, "vti")});
    }
    if (Status s = io::writeFileAtomic(dir_ + "/frames.csv", fc); !s) return fail(s.error().message);
    if (Status s = output::writePvd(dir_ + "/sections_xz.pvd", exz); !s) return fail(s.error().message);
    if (Status s = output::writePvd(dir_ + "/sections_xy.pvd", exy); !s) return fail(s.error().message);
  }
  ++samples_;
  seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
  ++timedSamples_;
}

// --- results -------------------------------------------------------------------------------

BandStats FieldProbe::windowStats() const {
  return summarizeBands(bands_, spec_.windowFrom, spec_.windowTo);
}

Status FieldProbe::writeMeta(bool withCosts) const {
  io::JsonWriter j;
  j.number("d50_m", d50_);
  j.string("kernel", spec_.kernel == CgKernel::Gaussian ? "gaussian" : "lucy");
  j.number("kernel_width_m", prm_.width);
  j.number("kernel_width_d50", spec_.width);
  j.number("kernel_cutoff_m", cgKernelCutoff(prm_.kernel, prm_.width));
  j.number("phi_radius_m", prm_.phiRadius);
  j.number("phi_radius_d50", spec_.phiRadius);
  j.number("spacing_m", line_.step(0));
  j.number("spacing_d50", spec_.spacing);
  j.number("speed_m_per_s", V_);
  j.number("surface_m", surface_);
  j.number("plate_tip_z_m", tipZ_);
  j.number("line_y_m", y0_);
  j.number("line_z_m", z0_);
  j.numbers("region_lo_m", {region_.lo.x(), region_.lo.y(), region_.lo.z()});
  j.numbers("region_hi_m", {region_.hi.x(), region_.hi.y(), region_.hi.z()});
  j.integer("nx", line_.count(0));
  j.integer("nz_xz", xz_.count(1));
  j.integer("ny_xy", xy_.count(1));
  j.number("rate_hz", spec_.rate);
  j.integer("steps_per_sample", every_);
  j.integer("section_every", spec_.sectionEvery);
  j.string("tool", spec_.tool);
  j.numbers("window_m", {spec_.windowFrom, spec_.windowTo});
  if (withCosts) {
    j.integer("samples", samples_);
    j.integer("frames", int64_t(frames_.size()));
    j.number("sample_seconds", seconds_);
    j.number("seconds_per_sample", timedSamples_ ? seconds_ / timedSamples_ : 0.0);
  }
  return io::writeFileAtomic(dir_ + "/fields.json", j.text());
}

Status FieldProbe::finish() {
  if (csv_) std::fflush(csv_);
  if (!started_) return error_;
  char b[400];
  // bands.csv: every sample's band
  std::string bc = "t_s,X_m,found,position_m,peak_per_s,baseline_per_s,fwhm_m,fwhm_d50,phi_band,flow_extent_m\n";
  for (const BandSample& s : bands_) {
    const ShearBand& k = s.band;
    const int m = std::snprintf(b, sizeof b, "%.9g,%.9g,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", s.t, s.X,
                                int(k.found), k.position, k.peak, k.baseline, k.fwhm, k.fwhmD50,
                                k.phiBand, k.flowExtent);
    bc.append(b, std::size_t(m));
  }
  if (Status s = io::writeFileAtomic(dir_ + "/bands.csv", bc); !s) fail(s.error().message);
  // the window-averaged plate-frame profile and its band (the paper's Fig. 14 and §5)
  io::JsonWriter j;
  j.numbers("window_m", {spec_.windowFrom, spec_.windowTo});
  j.integer("window_profiles", avg_.profiles());
  if (avg_.profiles() > 0) {
    std::string wc = "xi_m,speed_over_V,gamma_dot_per_s,phi_local,delta_phi,phi_cg,count\n";
    std::vector<double> xi, col[kColumns];
    for (std::size_t k = 0; k < avg_.bins(); ++k) {
      if (avg_.count(k, kPhiCg) == 0) continue;
      xi.push_back(avg_.xi(k));
      for (int c = 0; c < kColumns; ++c) col[c].push_back(avg_.mean(k, c));
      const int m = std::snprintf(b, sizeof b, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%lld\n", xi.back(),
                                  col[0].back(), col[1].back(), col[2].back(), col[3].back(),
                                  col[4].back(), (long long)avg_.count(k, kPhiCg));
      wc.append(b, std::size_t(m));
    }
    if (Status s = io::writeFileAtomic(dir_ + "/window_profile.csv", wc); !s) fail(s.error().message);
    BandSearch bs;
    bs.from = spec_.bandFrom * d50_;
    bs.d50 = d50_;
    bs.flowThreshold = spec_.flowThreshold;
    windowBand_ = detectShearBand(xi, col[kGammaDot], col[kPhiLocal], col[kSpeed], bs);
  }
  const ShearBand& w = windowBand_;
  j.boolean("band_found", w.found);
  j.number("band_position_m", w.position);
  j.number("band_peak_per_s", w.peak);
  j.number("band_fwhm_m", w.fwhm);
  j.number("band_fwhm_d50", w.fwhmD50);
  j.number("band_left_m", w.left);
  j.number("band_right_m", w.right);
  j.number("phi_band", w.phiBand);
  j.number("flow_extent_m", w.flowExtent);
  const BandStats st = windowStats();
  j.integer("samples_in_window", st.samples);
  j.integer("samples_with_band", st.found);
  j.number("sample_band_position_mean_m", st.position);
  j.number("sample_band_position_std_m", st.positionStd);
  j.number("sample_band_fwhm_mean_m", st.fwhm);
  j.number("sample_band_fwhm_std_m", st.fwhmStd);
  j.number("sample_phi_band_mean", st.phiBand);
  j.number("sample_flow_extent_mean_m", st.flowExtent);
  j.number("d50_m", d50_);
  if (Status s = io::writeFileAtomic(dir_ + "/shear_band.json", j.text()); !s) fail(s.error().message);
  if (Status s = writeMeta(true); !s) fail(s.error().message);
  return error_;
}

// --- checkpoint ----------------------------------------------------------------------------

std::string FieldProbe::saveState() const {
  if (csv_) std::fflush(csv_);
  ByteWriter w;
  w.put<uint32_t>(kStateVersion);
  w.put<uint8_t>(started_ ? 1 : 0);
  if (!started_) return w.bytes;
  w.put(firstStep_);
  w.put(nextStep_);
  w.put(every_);
  w.put<int32_t>(samples_);
  for (double v : {d50_, surface_, y0_, z0_, tipZ_, V_}) w.put(v);
  for (int a = 0; a < 3; ++a) w.put(region_.lo[a]);
  for (int a = 0; a < 3; ++a) w.put(region_.hi[a]);
  w.put(centrelineBytes_);
  w.putVector(refLine_);
  w.putVector(refXZ_);
  w.putVector(refXY_);
  w.putVector(bands_);
  w.putVector(frames_);
  w.put<int32_t>(avg_.profiles());
  w.putVector(avg_.sums());
  w.putVector(avg_.counts());
  return w.bytes;
}

bool FieldProbe::restoreState(const std::string& bytes) {
  ByteReader r(bytes.data(), bytes.size());
  uint32_t version = 0;
  uint8_t started = 0;
  if (!r.get(version) || version != kStateVersion || !r.get(started)) return false;
  started_ = started != 0;
  if (!started_) return true;
  int32_t samples = 0, profiles = 0;
  const uint64_t kMax = uint64_t(1) << 32;
  if (!r.get(firstStep_) || !r.get(nextStep_) || !r.get(every_) || !r.get(samples)) return false;
  for (double* v : {&d50_, &surface_, &y0_, &z0_, &tipZ_, &V_})
    if (!r.get(*v)) return false;
  for (int a = 0; a < 3; ++a)
    if (!r.get(region_.lo[a])) return false;
  for (int a = 0; a < 3; ++a)
    if (!r.get(region_.hi[a])) return false;
  if (!r.get(centrelineBytes_) || !r.getVector(refLine_, kMax) || !r.getVector(refXZ_, kMax) ||
      !r.getVector(refXY_, kMax) || !r.getVector(bands_, kMax) || !r.getVector(frames_, kMax) ||
      !r.get(profiles))
    return false;
  samples_ = samples;
  setupGrids();
  std::vector<double> sums;
  std::vector<int64_t> counts;
  if (!r.getVector(sums, kMax) || !r.getVector(counts, kMax)) return false;
  if (spec_.windowTo >= spec_.windowFrom) {
    if (sums.size() != avg_.sums().size() || counts.size() != avg_.counts().size()) return false;
    avg_.sums() = sums;
    avg_.counts() = counts;
    avg_.profileCount() = profiles;
  }
  // centreline.csv back to its length at the checkpoint, then appended to
  if (csv_) {
    std::fclose(csv_);
    csv_ = nullptr;
  }
  const std::string path = dir_ + "/centreline.csv";
  std::error_code ec;
  if (!fs::exists(path, ec) || fs::file_size(path, ec) < centrelineBytes_) {
    std::fprintf(stderr, "dem: %s is missing or shorter than at the checkpoint\n", path.c_str());
    return false;
  }
  fs::resize_file(path, centrelineBytes_, ec);
  if (ec) return false;
  reopen_ = true;
  return true;
}

}  // namespace dem
