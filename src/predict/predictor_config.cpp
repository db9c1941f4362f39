// Loading config/predictor.yaml (predictor_config.hpp).
#include "virtual_finishing/predict/predictor_config.hpp"

#include <algorithm>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"

namespace vf::predict {

using vf::dem::YamlReader;

namespace {

std::vector<std::string> read_names(const YamlReader& r, const std::string& key,
                                    const std::vector<std::string>& fallback) {
  if (!r.has(key)) return fallback;
  const YAML::Node n = r.node()[key];
  if (!n.IsSequence() || n.size() == 0) r.fail(key, "must be a non-empty list of region names");
  std::vector<std::string> names;
  for (const YAML::Node& item : n) {
    if (!item.IsScalar() || item.Scalar().empty()) r.fail(key, "must be a non-empty list of region names");
    const std::string name = item.Scalar();
    if (std::find(names.begin(), names.end(), name) != names.end())
      r.fail(key, "lists region '" + name + "' twice");
    names.push_back(name);
  }
  return names;
}

std::string one_of(const YamlReader& r, const std::string& key, const std::string& fallback,
                   std::initializer_list<const char*> allowed) {
  const std::string v = r.text(key, fallback);
  std::string list;
  for (const char* a : allowed) {
    if (v == a) return v;
    list += std::string(list.empty() ? "" : " or ") + a;
  }
  r.fail(key, "= '" + v + "': must be " + list);
}

}  // namespace

PredictorConfig parse_predictor_config(const YamlReader& r) {
  if (!r.node().IsMap()) {
    std::string where = r.where("");
    if (!where.empty() && where.back() == '.') where.pop_back();
    throw vf::dem::ConfigError(where + ": must be a map of predictor settings");
  }
  r.only_keys({"cell_size", "regions", "work", "sliding_work_weight", "model", "coefficient", "exponent", "ra0_um",
               "max_dra_percent", "fit_intensity_min", "fit_intensity_max", "profile_region", "plane_tolerance",
               "planarity_tolerance_deg"});
  PredictorConfig c;
  c.cell_size = r.positive("cell_size", c.cell_size);
  if (c.cell_size > 0.1) r.fail("cell_size", "must be at most 0.1 m");
  c.regions = read_names(r, "regions", c.regions);
  c.work = one_of(r, "work", c.work, {"loading", "total"});
  c.sliding_work_weight = r.in_range("sliding_work_weight", 0.0, 100.0, c.sliding_work_weight);
  c.model = one_of(r, "model", c.model, {"power_law"});
  c.coefficient = r.positive("coefficient", c.coefficient);
  c.exponent = r.positive("exponent", c.exponent);  // > 0: dRa rises with I_c (SPEC 9)
  c.ra0_um = r.positive("ra0_um", c.ra0_um);
  c.max_dra_percent = r.positive("max_dra_percent", c.max_dra_percent);
  if (c.max_dra_percent > 100.0) r.fail("max_dra_percent", "must be at most 100 (Ra cannot go below 0)");
  c.fit_intensity_min = r.positive("fit_intensity_min", c.fit_intensity_min);
  c.fit_intensity_max = r.positive("fit_intensity_max", c.fit_intensity_max);
  if (c.fit_intensity_max < c.fit_intensity_min) {
    std::ostringstream s;
    s << "= " << c.fit_intensity_max << ": must not be below fit_intensity_min = " << c.fit_intensity_min;
    r.fail("fit_intensity_max", s.str());
  }
  c.profile_region = r.text("profile_region", c.profile_region);
  if (std::find(c.regions.begin(), c.regions.end(), c.profile_region) == c.regions.end())
    r.fail("profile_region", "= '" + c.profile_region + "': must be one of the mapped regions");
  c.plane_tolerance = r.positive("plane_tolerance", c.plane_tolerance);
  c.planarity_tolerance_deg = r.positive("planarity_tolerance_deg", c.planarity_tolerance_deg);
  if (c.planarity_tolerance_deg > 10.0) r.fail("planarity_tolerance_deg", "must be at most 10 deg");
  return c;
}

PredictorConfig load_predictor_config(const std::string& yaml_path) {
  return parse_predictor_config(YamlReader::open(yaml_path).child("predictor"));
}

}  // namespace vf::predict
