#include "virtual_finishing/dem/state_file.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"

namespace vf::dem {

namespace {
constexpr const char* kMagic = "virtual_finishing body states v1";
}

std::vector<BodyState> body_states(const Simulation& sim, int first, int count) {
  const BodyStore& b = sim.bodies();
  std::vector<BodyState> out;
  for (int id = first; id < first + count; ++id) {
    const int i = sim.body_index(id);
    out.push_back({b.position[i], b.orientation[i], b.velocity[i], b.angular_velocity[i]});
  }
  return out;
}

void save_states(const std::string& path, const std::string& key, double time, const std::vector<BodyState>& states) {
  const std::filesystem::path p(path);
  if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
  // Written to a temporary name and renamed, so an interrupted save never leaves half a fill.
  const std::string tmp = path + ".part";
  {
    std::ofstream out(tmp);
    if (!out) throw ConfigError(path + ": cannot write the state file");
    out << kMagic << '\n' << "key: " << key << '\n';
    char line[512];
    std::snprintf(line, sizeof line, "time: %.17g\nbodies: %zu\n", time, states.size());
    out << line;
    for (const BodyState& s : states) {
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                    s.position.x(), s.position.y(), s.position.z(), s.orientation.w(), s.orientation.x(),
                    s.orientation.y(), s.orientation.z(), s.velocity.x(), s.velocity.y(), s.velocity.z(),
                    s.angular_velocity.x(), s.angular_velocity.y(), s.angular_velocity.z());
      out << line;
    }
    if (!out) throw ConfigError(path + ": writing the state file failed");
  }
  std::filesystem::rename(tmp, path);
}

std::vector<BodyState> load_states(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the state file");
  std::string magic, key_line, time_line, count_line;
  std::getline(in, magic);
  std::getline(in, key_line);
  std::getline(in, time_line);
  std::getline(in, count_line);
  if (magic != kMagic) throw ConfigError(path + ": not a body-state file (first line is not '" + kMagic + "')");
  if (key_line != "key: " + key)
    throw ConfigError(path + ": holds states for '" + key_line.substr(std::min<std::size_t>(5, key_line.size())) +
                      "', not for '" + key + "'");
  long count = -1;
  if (std::sscanf(count_line.c_str(), "bodies: %ld", &count) != 1 || count < 0)
    throw ConfigError(path + ": line 4 must be 'bodies: N'");
  std::vector<BodyState> states;
  states.reserve(count);
  std::string line;
  for (long i = 0; i < count; ++i) {
    double v[13];
    if (!std::getline(in, line)) throw ConfigError(path + ": truncated, " + std::to_string(i) + " of " + std::to_string(count) + " bodies");
    const std::string corrupt = path + ": line " + std::to_string(i + 5) + " is corrupt";
    std::istringstream s(line);
    for (double& x : v)
      if (!(s >> x) || !std::isfinite(x)) throw ConfigError(corrupt);
    // Kept as written, not normalised: an integrated body's quaternion is unit only to round-off,
    // and add_body normalises it once, for the run that pours as for every run that reuses the
    // fill (normalising it here as well changed the last bits, and made a clump bed's reused
    // fill another run than the one that poured it).
    const Quat q(v[3], v[4], v[5], v[6]);
    if (!(std::abs(q.norm() - 1.0) <= 1e-6))
      throw ConfigError(corrupt + " (its orientation is not a unit quaternion)");
    states.push_back({Vec3(v[0], v[1], v[2]), q, Vec3(v[7], v[8], v[9]), Vec3(v[10], v[11], v[12])});
  }
  return states;
}

}  // namespace vf::dem
