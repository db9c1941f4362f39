// What a machine run is made of (config `machine:` section) and the pouring of the fill.
#pragma once

#include <string>
#include <vector>

#include "virtual_finishing/dem/materials.hpp"
#include "virtual_finishing/dem/media_shape.hpp"
#include "virtual_finishing/dem/scene.hpp"
#include "virtual_finishing/dem/settings.hpp"
#include "virtual_finishing/experiments/experiment.hpp"

namespace vf::experiments {

// A workpiece or the force sensor, dropped into the running machine.
struct WorkpieceDrop {
  std::string type;               // "A", "B" or "sensor"
  std::string mesh_file;          // from config/workpieces.yaml
  std::string material;
  dem::Vec3 position = dem::Vec3::Zero();   // m, where the body frame's origin (cube centre) is dropped
  dem::Quat orientation = dem::Quat::Identity();
  double collision_radius = 0.0;  // m, spheres in its corners that meet the machine walls
};

struct MachineSetup {
  dem::WallConfig bowl, disc;     // from config/machine.yaml
  double bowl_radius = 0.0;       // m
  double wall_height = 0.0;       // m
  std::string media_file, media;  // config/media.yaml and the media type's name
  double media_mass = 0.0;        // kg
  double disc_speed_rpm = 0.0;    // min^-1
  std::vector<WorkpieceDrop> workpieces;
  double settle_time = 0.0;       // s, after the last layer is poured, disc at rest
  double spin_up_time = 0.0;      // s, disc running before the drop
  double duration = 0.0;          // s, after the drop
  std::string fill_cache;         // folder for settled fills; empty: never saved
  unsigned long seed = 1;
  double layer_clearance = 0.0;   // m, gap between a new layer and the bed below
  int pour_layers = 1;            // layers released together while pouring (fewer near the wall top)
  int profile_bins = 0;           // radial bins of the flow profile
  double profile_window = 0.0;    // s, averaging time at the end
  double progress_period = 0.0;   // s of simulated time between progress lines, after the disc starts
};

MachineSetup parse_machine_setup(const dem::YamlReader& params);

// What a settled fill belongs to, and its file name. The key names the media, the count, the
// machine's meshes, the seed and the pour, and ends in a fingerprint of everything else that
// shapes the bed: the clump, the materials of the pairs it touches, the engine's physics (f_k,
// timestep, gravity, fluid), the settling time, the pour's clearance and the meshes' bytes. A
// fill is reused only where all of them are the same; the thread count and what happens after
// the fill (disc speed, workpieces, duration) are not in it.
std::string fill_cache_key(const MachineSetup& s, const dem::MediaShape& shape, int media_material,
                           const dem::MaterialTable& materials, const dem::Settings& settings, long count);
std::string fill_file_name(const std::string& key);

// Pours `count` media bodies in layers (random orientations, from a seed), `pour_layers` at a
// time, each batch added when the one before has fallen clear; initialises the simulation with
// the first batch. Reports each batch through `log` (may be empty).
void pour_fill(dem::Simulation& sim, const dem::MediaShape& shape, int material, double density, int count,
               const MachineSetup& s, FrameSink* sink, double sink_period,
               const std::function<void(const std::string&)>& log);

}  // namespace vf::experiments
