#pragma once
// Plane walls with the same contact law as particle pairs (contact_law.hpp). Candidates
// (particles within r + skin of a wall) are collected at each neighbour rebuild; their
// tangential and rolling history is carried across rebuilds by (particle id, wall).
#include <string>
#include <vector>

#include "dem/effect.hpp"
#include "dem/model.hpp"

namespace dem {

class WallContacts : public Effect {
 public:
  explicit WallContacts(const Model& model);
  std::string name() const override { return "walls"; }
  uint32_t phases() const override { return kPhaseRebuild | kPhaseOwnedForces; }
  void onRebuild(StepContext& ctx) override;
  // in the step: each thread the candidates of its own particles, the law before the pair
  // sums, the additions after them
  void prepareOwnedForces(StepContext& ctx, const OwnedParticles& own) override;
  void addOwnedForces(StepContext& ctx, const OwnedParticles& own) override;
  // all of them, in a parallel region of its own (benchmarks: dem_bench phases)
  void addForces(StepContext& ctx) override;
  std::string saveState() const override;
  bool restoreState(const std::string& bytes) override;

  std::size_t touching(const StepContext& ctx) const;  // candidates in contact now

  // candidate arrays (public for the kernels and diagnostics)
  std::vector<int32_t> slot;   // particle slot
  std::vector<int64_t> pid;    // particle id
  std::vector<int32_t> wall;   // wall index
  std::vector<double> hist;    // width doubles per candidate
  // this step's force and torque per candidate (kForceWidth doubles; zero out of contact),
  // from the law to the addition
  static constexpr int kForceWidth = 6;
  std::vector<double> force;

  // a wall as the kernel's loop reads it: plain doubles (Wall holds a name and Eigen vectors)
  struct Plane {
    double px, py, pz, nx, ny, nz;
    int32_t material;
  };
  const std::vector<Plane>& planes() const { return planes_; }

  using Kernel = void (*)(WallContacts&, StepContext&, int64_t i0, int64_t i1);  // particles
  using AddKernel = void (*)(const WallContacts&, StepContext&, int64_t i0, int64_t i1);

 private:
  std::vector<Plane> planes_;  // walls_, flat, built once
  std::vector<Wall> walls_;
  int width_ = 0;
  Kernel kernel_ = nullptr;
  AddKernel add_ = nullptr;
};

}  // namespace dem
