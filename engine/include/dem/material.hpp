#pragma once
// Materials by name and the pair table of contact parameters (particle-particle,
// particle-wall, particle-tool). Every pair of materials that can touch has one row.
#include <cstdint>
#include <string>
#include <vector>

namespace dem {

struct Material {
  std::string name;
  double density = 0.0;  // kg/m^3; 0 for walls and tools (they are not integrated)
};

// Contact parameters of one material pair, Kobayakawa et al. (2018) Table I.
struct PairParams {
  double kn = 0.0;    // normal spring, N/m
  double kt = 0.0;    // tangential spring, N/m (the rolling spring k_r = k_t, paper §1)
  double e = 1.0;     // coefficient of restitution, (0, 1]
  double muS = 0.0;   // sliding friction, Eq. (4)
  double muR = 0.0;   // rolling friction, Eq. (8)
  // Derived by MaterialTable::setPair: eta_n = dampN sqrt(m), eta_t = eta_r = dampT sqrt(m),
  // with dampN = dampingFactor(e) sqrt(k_n), dampT = dampingFactor(e) sqrt(k_t), Eqs. (9)-(10).
  double cDamp = 0.0;
  double dampN = 0.0;
  double dampT = 0.0;
  bool defined = false;
};

// -2 ln(e) / sqrt(pi^2 + ln(e)^2): the factor of Eqs. (9)-(10) (Tsuji et al. 1993).
double dampingFactor(double e);

class MaterialTable {
 public:
  // Adds a material; returns its index. Names are unique.
  int add(Material m);
  // Index of a material by name, or -1.
  int find(const std::string& name) const;
  std::size_t size() const { return materials_.size(); }
  const Material& material(int i) const { return materials_[i]; }
  // Sets the symmetric pair row (a, b) and derives cDamp.
  void setPair(int a, int b, PairParams p);
  const PairParams& pair(int a, int b) const { return pairs_[a * materials_.size() + b]; }

 private:
  std::vector<Material> materials_;
  std::vector<PairParams> pairs_;  // n x n, symmetric
};

}  // namespace dem
