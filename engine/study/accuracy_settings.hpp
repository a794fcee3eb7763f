#pragma once
// The numerical settings of a scene as the accuracy study compares them (AccuracySettings,
// dem/studies/accuracy_study.hpp), and a scene changed to other settings: what a study point is.
#include "dem/error.hpp"
#include "dem/model.hpp"
#include "integrate/time_step.hpp"
#include "run/bed_sizes.hpp"
#include "dem/studies/accuracy_study.hpp"

namespace dem {

// The limits of the bed's lightest particles (contact time, stability limit).
TimeStepLimits limitsOf(const Model& m, const BedSizes& bed);
// The same for a study's scene (a falling bed: no file is read).
TimeStepLimits limitsOf(const Scene& scene);

// The settings of a scene whose bed has these particles; k_n is the pair row of the material
// most of them have.
AccuracySettings settingsOf(const Model& m, const BedSizes& bed);
// The reference settings of a study's scene (a falling bed: no file is read).
AccuracySettings settingsOf(const Scene& scene);

// The base scene's model and bed changed to the settings s (the reference is ref), the
// model validated.
Status applySettings(Model& m, FallingBedSpec& bed, const AccuracySettings& s,
                     const AccuracySettings& ref);

}  // namespace dem
