// Media types as described in config/media.yaml: the true solid, the clump parameters, the
// material, and the quality limits the clump must meet (checked when the file is loaded).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "virtual_finishing/dem/clump_builder.hpp"
#include "virtual_finishing/dem/media_shape.hpp"

namespace vf::dem {

struct ClumpLimits {
  double max_volume_error = 0.0;      // -, largest |volume error| of the clump (fraction)
  double max_surface_distance = 0.0;  // m, largest two-sided surface distance
};

struct MediaType {
  std::string name;       // e.g. "RS 07/15 ZS"
  std::string material;   // a material of config/materials.yaml, e.g. "ceramic"
  MediaShape shape;       // true solid, mass properties per unit density, clump
  ClumpLimits limits;
  ClumpQuality quality;   // measured at load
};

using MediaLog = std::function<void(const std::string&)>;

// Loads every media type of the file (key `media`, a list). Each is validated (ConfigError naming
// the file and the key), its clump built and measured; the quality is reported through `log`
// (one line per type) and a clump outside its limits is refused (ConfigError naming the key).
std::vector<MediaType> load_media(const std::string& yaml_path, const MediaLog& log = {});

// Loads only the media type called `name` (the others are validated but their clumps not built);
// ConfigError listing the known names when there is none.
MediaType load_media_type(const std::string& yaml_path, const std::string& name, const MediaLog& log = {});

// One line: name, shape, mass and principal inertia for the density, equivalent diameter.
std::string describe_mass(const MediaType& media, double density);

}  // namespace vf::dem
