// Loading config/media.yaml (media_config.hpp).
#include "virtual_finishing/dem/media_config.hpp"

#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"

namespace vf::dem {

namespace {

constexpr double kMm = 1e-3;
constexpr double kDeg = kPi / 180.0;

struct Entry {
  MediaShapeParams params;
  std::string material;
  ClumpLimits limits;
};

// Reads one item of `media` (r is the item, source its "file: media[i]").
Entry parse_entry(const YamlReader& r, const std::string& source) {
  Entry e;
  MediaShapeParams& p = e.params;
  p.source = source;
  p.name = r.text("name");
  if (p.name.empty()) r.fail("name", "must not be empty");
  e.material = r.text("material");
  const std::string shape = r.text("shape");
  SolidShape& s = p.solid;
  if (shape == "sphere") {
    r.only_keys({"name", "material", "shape", "diameter_mm", "clump", "limits"});
    s.kind = MediaKind::Sphere;
    s.diameter = r.number("diameter_mm") * kMm;
  } else if (shape == "cylinder" || shape == "prism") {
    s.kind = shape == "cylinder" ? MediaKind::AngleCutCylinder : MediaKind::AngleCutPrism;
    const char* size_key = shape == "cylinder" ? "diameter_mm" : "edge_mm";
    r.only_keys({"name", "material", "shape", size_key, "length_mm", "end_cut_deg", "clump", "limits"});
    (shape == "cylinder" ? s.diameter : s.edge) = r.number(size_key) * kMm;
    s.length = r.number("length_mm") * kMm;
    s.end_cut = r.number("end_cut_deg", 0.0) * kDeg;
  } else {
    r.fail("shape", "= '" + shape + "': must be sphere, cylinder or prism");
  }

  const YamlReader c = r.child("clump");
  c.only_keys({"sphere_count", "max_protrusion_mm", "min_radius_fraction"});
  const double count = c.number("sphere_count");
  if (count != std::floor(count) || std::abs(count) > 1e6) {
    std::ostringstream v;
    v << "= " << count << ": must be a whole number";
    c.fail("sphere_count", v.str());
  }
  p.clump.sphere_count = static_cast<int>(count);
  p.clump.max_protrusion = c.number("max_protrusion_mm", 0.0) * kMm;
  p.clump.min_radius_fraction = c.number("min_radius_fraction", ClumpParams().min_radius_fraction);

  const YamlReader l = r.child("limits");
  l.only_keys({"max_volume_error_percent", "max_surface_distance_mm"});
  e.limits.max_volume_error = l.positive("max_volume_error_percent") / 100.0;
  e.limits.max_surface_distance = l.positive("max_surface_distance_mm") * kMm;
  check_params(p);
  return e;
}

std::vector<Entry> parse_file(const std::string& yaml_path) {
  const YamlReader root = YamlReader::open(yaml_path);
  root.only_keys({"media"});
  const YamlReader list = root.child("media");
  if (!list.node().IsSequence() || list.size() == 0)
    throw ConfigError(root.where("media") + ": must be a non-empty list of media types");
  std::vector<Entry> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlReader item = list.item(i);
    if (!item.node().IsMap()) throw ConfigError(root.where("media") + "[" + std::to_string(i) + "]: must be a map");
    out.push_back(parse_entry(item, yaml_path + ": media[" + std::to_string(i) + "]"));
    if (!names.insert(out.back().params.name).second)
      item.fail("name", "= '" + out.back().params.name + "': defined twice");
  }
  return out;
}

MediaType build(const Entry& e, const MediaLog& log) {
  MediaType m;
  m.name = e.params.name;
  m.material = e.material;
  m.limits = e.limits;
  m.shape = make_media_shape(e.params);
  m.quality = clump_quality(m.shape);
  const ClumpQuality& q = m.quality;
  std::ostringstream lim;
  lim << std::setprecision(3) << " (limits: |volume error| <= " << 100.0 * e.limits.max_volume_error
      << " %, surface distance <= " << 1e3 * e.limits.max_surface_distance << " mm)";
  if (log) log(describe_quality(m.name, q) + lim.str());
  if (std::abs(q.volume_error) > e.limits.max_volume_error || q.surface_distance > e.limits.max_surface_distance) {
    std::ostringstream s;
    s << e.params.where("limits") << ": the clump of '" << m.name << "' (clump.sphere_count = "
      << e.params.clump.sphere_count << ") misses its quality limits: " << describe_quality(m.name, q) << lim.str()
      << "; change the clump parameters or the limits (limits.max_volume_error_percent, "
         "limits.max_surface_distance_mm)";
    throw ConfigError(s.str());
  }
  return m;
}

}  // namespace

std::vector<MediaType> load_media(const std::string& yaml_path, const MediaLog& log) {
  std::vector<MediaType> out;
  for (const Entry& e : parse_file(yaml_path)) out.push_back(build(e, log));
  return out;
}

MediaType load_media_type(const std::string& yaml_path, const std::string& name, const MediaLog& log) {
  const std::vector<Entry> entries = parse_file(yaml_path);
  std::string known;
  for (const Entry& e : entries) {
    if (e.params.name == name) return build(e, log);
    known += (known.empty() ? "'" : ", '") + e.params.name + "'";
  }
  throw ConfigError(yaml_path + ": media: no media type '" + name + "' (known: " + known + ")");
}

std::string describe_mass(const MediaType& media, double density) {
  const ShapeMassProperties& m = media.shape.mass;
  std::ostringstream s;
  s << std::setprecision(4) << media.name << " (" << media_kind_name(media.shape.params.solid.kind)
    << "): volume " << m.volume * 1e9 << " mm^3, mass " << density * m.volume * 1e3 << " g, principal inertia ["
    << density * m.principal_moments.x() << ", " << density * m.principal_moments.y() << ", "
    << density * m.principal_moments.z() << "] kg m^2, equivalent diameter " << m.equivalent_diameter * 1e3 << " mm";
  return s.str();
}

}  // namespace vf::dem
