#pragma once
// The files of a plate drag's folder that a stopped drag is taken back up from, written and
// read back: drag.csv (the averaged series), drag_state.json (the drag's state beside
// drag.ckpt) and surface_before.csv (a SurfaceProfile). Numbers are written to round-trip
// where a resumed drag computes with them.
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/drag_series.hpp"
#include "study/plate_drag_profile.hpp"

namespace dem {

// The drag's own state beside its checkpoint: where the plate started, when the drag starts
// (after the rest), what the insertion removed, the window of the averager in progress.
struct DragState {
  double x0 = 0.0, y0 = 0.0, z0 = 0.0;  // m, the plate's position when it was added
  double tStart = 0.0;                  // s, the world's time at which the ramp begins
  int64_t removed = 0;                  // particles the insertion removed
  DragAverager::Partial partial;
  // wall time of the earlier calls of a resumed run (all of it, and the drag loop's), up to
  // the checkpoint resumed from; unknown (< 0) in a state written before they were recorded
  double wallBefore = 0.0, dragWallBefore = 0.0;
};

std::string dragStateJson(const DragState& s);
// false: the file is missing or lacks a key the drag needs
bool readDragState(const std::string& path, DragState& s);

// t_s, X_m, Fx_N, Fy_N, Fz_N, one row per averaged sample
std::string dragCsv(const std::vector<DragSample>& s);
// appends the rows of a file dragCsv wrote; false: missing or malformed
bool readDragCsv(const std::string& path, std::vector<DragSample>& out);

// x_m, h_m, h_full_width_m and, where counted, particle_volume_m3
std::string profileCsv(const SurfaceProfile& p);
// false: missing, malformed or empty
bool readProfile(const std::string& path, SurfaceProfile& p);

}  // namespace dem
