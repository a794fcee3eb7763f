#pragma once
// Whether a plate drag can give the measures it asks for, checked before its first step
// (issue 41): a scene that is valid YAML but physically off (a plate below the floor, a
// window that holds no averaged sample) is refused, naming the key, its value and what would
// be valid, rather than run to a plausible-looking summary. Two stages:
//   - checkPlateDragConfig, from the scene alone (loadPlateDragConfig and runPlateDrag call
//     it): the sampling of the windows, the drag path in the container, the phi_f ranges and
//     the fields window, the Froude number, and the depth against the highest bed the
//     falling bed's particles could make;
//   - checkPlateOnBed, once the bed is there and its surface measured, before the insertion
//     (insertPlate calls it): the depth against the measured bed, the profile bins of the
//     bed's own mean diameter.
// An error stops the run; a warning is printed (PlateDragOptions::warningsAreErrors makes
// warnings errors).
#include <string>
#include <vector>

#include "dem/studies/plate_drag.hpp"

namespace dem {

namespace io {
class YamlMap;
}

// Records where the keys of a plate_drag: map (or of a map of the same keys, as the accuracy
// study's drag:) were written, for the checks' messages.
void notePlateDragKeys(const io::YamlMap& drag, PlateDragKeys& keys);

// Averaged samples a force window must hold: <F_D>, sigma_F and F_max of fewer are the
// noise of a few samples, not a measure (the paper's steady window holds 200 at 200 Hz).
inline constexpr int kMinWindowSamples = 10;
// Above this Froude number V^2 / (g d), d the tip depth, the inertia of the grains the plate
// accelerates (rho V^2 per unit area) is more than about a tenth of the quasi-static
// resistance (rho g d times an earth-pressure coefficient of a few), which the paper's
// measures assume is all there is. The paper drags at 0.013, configs/plate_drag_small.yaml
// at 0.057.
inline constexpr double kMaxQuasiStaticFroude = 0.1;
// A poured bed of frictional spheres settles above random loose packing (about 0.55; the
// engine's beds measure 0.567-0.638): at 0.5 its height bounds any bed its particles make.
inline constexpr double kLoosestBedPacking = 0.5;
// The packing fractions a bed of spheres can have: random loose packing and below leaves
// room for a dilated pile (0.3); Kepler's bound pi / sqrt(18) for the densest. A balance
// that gives a phi outside them measured something else (summary.json says n/a).
inline constexpr double kMinPacking = 0.3;
inline constexpr double kMaxPacking = 0.74048;
// The drag must end this many tip depths short of the end wall: the heap the plate pushes
// ahead of it is about as long as the plate is deep, and a wall inside it presses into the
// flow that the steady window measures.
inline constexpr double kEndWallClearanceDepths = 1.0;

struct PlateDragFindings {
  std::vector<std::string> errors, warnings;  // whole messages: file:line: key: ...
  bool ok() const { return errors.empty(); }
  // the errors, then the warnings ("warning: ..."; with warningsAreErrors as refusals), one
  // per line
  std::string message(bool warningsAreErrors = false) const;
  bool refuses(bool warningsAreErrors) const {
    return !errors.empty() || (warningsAreErrors && !warnings.empty());
  }
};

// The averaged samples the drag will record, worked out from the drag's motion (the ramp,
// then V) and its averaging windows of 1/average_rate, as DragAverager makes them: with the
// time step dt (> 0), each window is the whole steps that first reach 1/average_rate.
struct ExpectedSamples {
  int total = 0;      // samples over the whole drag
  int steady = 0;     // with X in the steady window
  int yield = 0;      // with X in [0, yield_distance]
  double lastX = 0.0; // m, the last sample's X
  double travelPerSample = 0.0;  // m, V / average_rate
};
ExpectedSamples expectedSamples(const PlateDragSpec& d, double dt = 0.0);

// The checks that need the scene only.
PlateDragFindings checkPlateDragConfig(const PlateDragConfig& cfg);

// The checks that need the bed: its measured free surface (m) and its particles' mean
// diameter (m). `file` and `keys` name the scene's keys as checkPlateDragConfig does.
PlateDragFindings checkPlateOnBed(const std::string& file, const PlateDragKeys& keys,
                                  const Model& scene, const PlateDragSpec& d, double surface,
                                  double meanDiameter);

}  // namespace dem
