#include "virtual_finishing/dem/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"

namespace vf::dem {

namespace {

// Merged as `rosparam set` merges a dictionary, so that "--set dem_overrides={fluid: ...}" does
// not drop the experiment's own dem_overrides.
void merge_into(YAML::Node target, const YAML::Node& value) {
  if (!target.IsMap() || !value.IsMap()) {
    target = value;
    return;
  }
  for (const auto& entry : value) merge_into(target[entry.first.as<std::string>()], entry.second);
}

}  // namespace

YamlReader YamlReader::open(const std::string& file) {
  try {
    return YamlReader(YAML::LoadFile(file), file);
  } catch (const YAML::BadFile&) {
    throw ConfigError(file + ": cannot open the file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(file + ": not valid YAML: " + e.what());
  }
}

YamlReader YamlReader::open(const std::string& file, const std::vector<std::string>& overrides) {
  YamlReader r = open(file);
  for (const std::string& o : overrides) {
    const std::size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("override '" + o + "': must be key.path=value");
    const std::string path = o.substr(0, eq);
    YAML::Node value;
    try {
      value = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw ConfigError("override '" + o + "': the value is not valid YAML: " + e.what());
    }
    // Walk down the maps; yaml-cpp nodes are references, so assigning the last one edits the tree.
    std::vector<YAML::Node> chain{r.node_};
    std::size_t start = 0;
    for (;;) {
      const std::size_t dot = path.find('.', start);
      const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      // A number indexes a list ("machine.workpieces.0.type=B").
      const bool index = !key.empty() && key.find_first_not_of("0123456789") == std::string::npos;
      if (index && chain.back().IsSequence()) {
        const std::size_t i = std::stoul(key);
        if (i >= chain.back().size())
          throw ConfigError(file + ": override '" + o + "': " + path.substr(0, start) + " has no item " + key);
        if (dot == std::string::npos) {
          merge_into(chain.back()[i], value);
          break;
        }
        chain.push_back(chain.back()[i]);
        start = dot + 1;
        continue;
      }
      if (key.empty() || !chain.back().IsMap())
        throw ConfigError(file + ": override '" + o + "': " + path.substr(0, start) + " is not a section");
      if (dot == std::string::npos) {
        merge_into(chain.back()[key], value);
        break;
      }
      if (!chain.back()[key].IsDefined())
        throw ConfigError(file + ": override '" + o + "': no section " + path.substr(0, dot));
      chain.push_back(chain.back()[key]);
      start = dot + 1;
    }
  }
  return r;
}

std::string YamlReader::where(const std::string& key) const {
  return file_ + ": " + (path_.empty() ? key : path_ + "." + key);
}

void YamlReader::fail(const std::string& key, const std::string& why) const {
  throw ConfigError(where(key) + ": " + why);
}

YamlReader YamlReader::child(const std::string& key) const {
  if (!has(key)) fail(key, "missing");
  return YamlReader(node_[key], file_, path_.empty() ? key : path_ + "." + key);
}

YamlReader YamlReader::item(std::size_t i) const {
  return YamlReader(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
}

double YamlReader::number(const std::string& key) const {
  if (!has(key)) fail(key, "missing");
  try {
    const double v = node_[key].as<double>();
    if (!std::isfinite(v)) fail(key, "must be a finite number");
    return v;
  } catch (const YAML::Exception&) {
    fail(key, "must be a number, got '" + node_[key].as<std::string>("?") + "'");
  }
}

double YamlReader::number(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

std::string YamlReader::text(const std::string& key) const {
  if (!has(key)) fail(key, "missing");
  if (node_[key].IsNull()) return "";  // "key:" in a file, "key=" in an override: nothing
  try {
    return node_[key].as<std::string>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a string");
  }
}

std::string YamlReader::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

Vec3 YamlReader::vec3(const std::string& key) const {
  if (!has(key)) fail(key, "missing");
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() != 3) fail(key, "must be a list of 3 numbers [x, y, z]");
  try {
    return Vec3(n[0].as<double>(), n[1].as<double>(), n[2].as<double>());
  } catch (const YAML::Exception&) {
    fail(key, "must be a list of 3 numbers [x, y, z]");
  }
}

std::vector<double> YamlReader::numbers(const std::string& key, std::size_t min_count, std::size_t max_count,
                                        const std::string& what) const {
  if (!has(key)) fail(key, "missing");
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() < min_count || n.size() > max_count) fail(key, "must be " + what);
  std::vector<double> out;
  try {
    for (const YAML::Node& v : n) out.push_back(v.as<double>());
  } catch (const YAML::Exception&) {
    fail(key, "must be " + what + " of numbers");
  }
  for (double v : out)
    if (!std::isfinite(v)) fail(key, "must be " + what + " of finite numbers");
  return out;
}

Vec3 YamlReader::vec3(const std::string& key, const Vec3& fallback) const {
  return has(key) ? vec3(key) : fallback;
}

bool YamlReader::flag(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  try {
    return node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "must be true or false");
  }
}

double YamlReader::positive(const std::string& key) const {
  const double v = number(key);
  if (!(v > 0.0)) {
    std::ostringstream s;
    s << "= " << v << ": must be > 0";
    fail(key, s.str());
  }
  return v;
}

double YamlReader::positive(const std::string& key, double fallback) const {
  return has(key) ? positive(key) : fallback;
}

double YamlReader::in_range(const std::string& key, double lo, double hi, double fallback) const {
  const double v = number(key, fallback);
  if (v < lo || v > hi) {
    std::ostringstream s;
    s << "= " << v << ": must be in [" << lo << ", " << hi << "]";
    fail(key, s.str());
  }
  return v;
}

int YamlReader::whole(const std::string& key, int lo, int hi) const {
  const double v = number(key);
  std::ostringstream shown;
  shown.precision(12);
  shown << "= " << v << ": must be ";
  if (v != std::floor(v)) fail(key, shown.str() + "a whole number");
  if (v < lo || v > hi) fail(key, shown.str() + "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(v);
}

int YamlReader::whole(const std::string& key, int lo, int hi, int fallback) const {
  return has(key) ? whole(key, lo, hi) : fallback;
}

void YamlReader::only_keys(std::initializer_list<const char*> allowed) const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    const bool known = std::any_of(allowed.begin(), allowed.end(),
                                   [&](const char* a) { return key == a; });
    if (!known) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      fail(key, "unknown key (known: " + list + ")");
    }
  }
}

std::string resolve_path(const std::string& file, const std::string& relative) {
  const std::filesystem::path p(relative);
  if (p.is_absolute()) return relative;
  return (std::filesystem::path(file).parent_path() / p).lexically_normal().string();
}

}  // namespace vf::dem
