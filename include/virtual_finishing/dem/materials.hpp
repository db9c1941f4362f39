// Materials and the contact parameters of every pair of materials (SPEC sections 2 and 4).
#pragma once

#include <string>
#include <vector>

namespace vf::dem {

struct Material {
  std::string name;
  double density = 0.0;          // kg/m^3
  double youngs_modulus = 0.0;   // Pa
  double poisson_ratio = 0.0;    // -
};

// Contact parameters of one unordered pair of materials.
struct PairParams {
  double friction = 0.0;         // static Coulomb coefficient mu, -
  double restitution = 1.0;      // normal coefficient of restitution e, (0, 1]
  double damping_ratio = 0.0;    // zeta = -ln e / sqrt(pi^2 + ln^2 e), derived from e
  double stiffness = 0.0;        // N/m; > 0 overrides k_n = f_k E L (benchmark cases only)
  double rolling_friction = 0.0; // mu_r, -: rolling resistance torque mu_r R* F_n (0: none)
};

double damping_ratio_from_restitution(double e);

class MaterialTable {
 public:
  // Adds a material and returns its id. Names must be unique.
  int add(const Material& m);
  // Sets the parameters of the pair (a, b); validates mu >= 0 and 0 < e <= 1.
  void set_pair(int a, int b, PairParams p);

  int id(const std::string& name) const;  // throws ConfigError for an unknown name
  bool has(const std::string& name) const;
  const Material& material(int id) const { return materials_[id]; }
  const PairParams& pair(int a, int b) const { return pairs_[a * kMaxMaterials + b]; }
  int size() const { return static_cast<int>(materials_.size()); }
  // Gives every pair set so far the rolling friction mu_r (an experiment's `rolling_friction`:
  // the diagnosis's rolling-resistance candidate); refuses mu_r outside [0, 1].
  void set_rolling_friction(double mu_r);
  // Some pair resists rolling (the force loops then apply RollingResistance).
  bool any_rolling_friction() const;
  // Throws ConfigError naming the first pair of materials that has no parameters.
  void require_complete(const std::string& source) const;

  static constexpr int kMaxMaterials = 16;

 private:
  std::vector<Material> materials_;
  std::vector<PairParams> pairs_ = std::vector<PairParams>(kMaxMaterials * kMaxMaterials);
  std::vector<char> pair_set_ = std::vector<char>(kMaxMaterials * kMaxMaterials, 0);
};

// Loads `materials:` and `pairs:` from a YAML file; every error names the file and key.
MaterialTable load_materials(const std::string& yaml_path);

}  // namespace vf::dem
