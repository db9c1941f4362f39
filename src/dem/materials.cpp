#include "virtual_finishing/dem/materials.hpp"

#include <cmath>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/types.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"

namespace vf::dem {

double damping_ratio_from_restitution(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(kPi * kPi + l * l);
}

int MaterialTable::add(const Material& m) {
  if (has(m.name)) throw ConfigError("material '" + m.name + "' is defined twice");
  if (size() >= kMaxMaterials) throw ConfigError("more than 16 materials");
  materials_.push_back(m);
  return size() - 1;
}

bool MaterialTable::any_rolling_friction() const {
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (pair_set_[k] && pairs_[k].rolling_friction > 0.0) return true;
  return false;
}

void MaterialTable::set_rolling_friction(double mu_r) {
  if (!(mu_r >= 0.0 && mu_r <= 1.0)) throw ConfigError("rolling_friction must be in [0, 1]");
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (pair_set_[k]) pairs_[k].rolling_friction = mu_r;
}

void MaterialTable::set_pair(int a, int b, PairParams p) {
  if (p.friction < 0.0) throw ConfigError("friction must be >= 0");
  if (!(p.restitution > 0.0 && p.restitution <= 1.0)) throw ConfigError("restitution must be in (0, 1]");
  if (!(p.rolling_friction >= 0.0 && p.rolling_friction <= 1.0)) throw ConfigError("rolling_friction must be in [0, 1]");
  p.damping_ratio = damping_ratio_from_restitution(p.restitution);
  pairs_[a * kMaxMaterials + b] = pairs_[b * kMaxMaterials + a] = p;
  pair_set_[a * kMaxMaterials + b] = pair_set_[b * kMaxMaterials + a] = 1;
}

bool MaterialTable::has(const std::string& name) const {
  for (const auto& m : materials_)
    if (m.name == name) return true;
  return false;
}

int MaterialTable::id(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (materials_[i].name == name) return i;
  std::string known;
  for (const auto& m : materials_) known += (known.empty() ? "" : ", ") + m.name;
  throw ConfigError("unknown material '" + name + "' (known: " + known + ")");
}

void MaterialTable::require_complete(const std::string& source) const {
  for (int a = 0; a < size(); ++a)
    for (int b = a; b < size(); ++b)
      if (!pair_set_[a * kMaxMaterials + b])
        throw ConfigError(source + ": pairs: no entry for the pair [" + materials_[a].name + ", " +
                          materials_[b].name + "] (every pair of materials needs friction and restitution)");
}

MaterialTable load_materials(const std::string& yaml_path) {
  const YamlReader root = YamlReader::open(yaml_path);
  root.only_keys({"materials", "pairs"});
  MaterialTable table;
  const YamlReader mats = root.child("materials");
  if (!mats.node().IsMap() || mats.size() == 0) root.fail("materials", "must be a map of material names");
  for (const auto& kv : mats.node()) {
    const std::string name = kv.first.as<std::string>();
    const YamlReader m = mats.child(name);
    m.only_keys({"density", "youngs_modulus", "poisson_ratio"});
    Material mat;
    mat.name = name;
    mat.density = m.positive("density");
    mat.youngs_modulus = m.positive("youngs_modulus");
    mat.poisson_ratio = m.in_range("poisson_ratio", -1.0, 0.5, 0.3);
    table.add(mat);
  }
  const YamlReader pairs = root.child("pairs");
  if (!pairs.node().IsSequence()) root.fail("pairs", "must be a list of {materials: [a, b], friction, restitution}");
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const YamlReader p = pairs.item(i);
    p.only_keys({"materials", "friction", "restitution", "stiffness", "rolling_friction"});
    const YAML::Node names = p.node()["materials"];
    if (!names.IsSequence() || names.size() != 2) p.fail("materials", "must name two materials [a, b]");
    int ids[2];
    for (int k = 0; k < 2; ++k) {
      if (!names[k].IsScalar()) p.fail("materials", "must name two materials [a, b]");
      const std::string n = names[k].as<std::string>();
      if (!table.has(n)) p.fail("materials", "unknown material '" + n + "'");
      ids[k] = table.id(n);
    }
    PairParams params;
    params.friction = p.number("friction");
    if (params.friction < 0.0) p.fail("friction", "= " + std::to_string(params.friction) + ": must be >= 0");
    params.restitution = p.number("restitution");
    if (!(params.restitution > 0.0 && params.restitution <= 1.0))
      p.fail("restitution", "= " + std::to_string(params.restitution) + ": must be in (0, 1]");
    params.stiffness = p.has("stiffness") ? p.positive("stiffness") : 0.0;
    params.rolling_friction = p.in_range("rolling_friction", 0.0, 1.0, 0.0);
    table.set_pair(ids[0], ids[1], params);
  }
  table.require_complete(yaml_path);
  return table;
}

}  // namespace vf::dem
