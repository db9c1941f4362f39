// Free bodies with mesh surfaces (workpieces, force sensor): they rest on the machine walls
// through their collision spheres, media touch their triangles, and the reactions move them.
#include <gtest/gtest.h>

#include "virtual_finishing/dem/materials.hpp"
#include "virtual_finishing/dem/mesh_body.hpp"
#include "virtual_finishing/dem/scene.hpp"

using namespace vf::dem;

namespace {

const std::string kRoot = VF_SOURCE_DIR;

struct Scene {
  MaterialTable materials = load_materials(kRoot + "/config/materials.yaml");
  TriangleMesh sensor_mesh = load_stl(kRoot + "/meshes/force_sensor.stl", {});
  int steel = materials.id("sensor_steel"), ceramic = materials.id("ceramic"), pu = materials.id("polyurethane");
};

class Recorder : public ContactObserver {
 public:
  void on_step(double, const std::vector<ContactState>& active) override {
    for (const ContactState& c : active)
      if (c.mesh == surface) touched_regions.push_back(c.triangle);
  }
  int surface = -1;
  std::vector<int> touched_regions;  // triangles touched on the surface
};

}  // namespace

TEST(MeshBody, SensorRestsUprightOnThePlateWithItsWeight) {
  Scene s;
  Settings set;
  set.timestep_fraction = 0.5;
  Simulation sim(s.materials, set);
  const double edge = 0.053795;
  const MeshBody sensor = make_mesh_body(s.sensor_mesh, s.steel, 3610.0, 0.002, Vec3(0, 0, 0.5 * edge + 0.002));
  const int b = add_mesh_body(sim, sensor);
  // The body needs at least the 8 cube corners; a media sphere is needed for a timestep scale.
  EXPECT_GE(sensor.spec.spheres.size(), 8u);
  sim.add_body(solid_sphere(0.005, 2520.0, s.ceramic, Vec3(0.3, 0.0, 0.005)));
  const int plate = sim.add_wall(make_plate("plate", 0.5, 0.5, 0.0, 4, 4), s.pu);
  sim.initialize();
  sim.run_until(0.6);
  const double weight = sim.bodies().mass[b] * 9.81 + sim.bodies().mass[1] * 9.81;
  EXPECT_NEAR(-sim.wall_load(plate).z(), weight, 0.005 * weight);  // the bodies press down on it
  EXPECT_NEAR(sim.bodies().mass[b], 0.562, 0.002);
  // Upright: the contact body's axis (+z of the mesh frame) still points up.
  const Quat mesh_to_world = sim.bodies().orientation[b] * sensor.mass.principal_to_shape.conjugate();
  EXPECT_GT((mesh_to_world * Vec3::UnitZ()).z(), 0.999);
  EXPECT_LT(sim.bodies().velocity[b].norm(), 1e-3);
}

TEST(MeshBody, MediaHitTheContactBodyAndPushTheSensor) {
  Scene s;
  Settings set;
  set.gravity = Vec3::Zero();
  set.timestep_fraction = 0.5;
  Simulation sim(s.materials, set);
  const MeshBody sensor = make_mesh_body(s.sensor_mesh, s.steel, 3610.0, 0.002, Vec3::Zero());
  const int b = add_mesh_body(sim, sensor);
  const int surface = static_cast<int>(sim.walls().size()) - 1;
  // A sphere flies down onto the centre of the contact body (top at z = edge/2 + 1 mm).
  BodySpec ball = solid_sphere(0.005, 2520.0, s.ceramic, Vec3(0.0, 0.0, 0.04));
  ball.velocity = Vec3(0.0, 0.0, -1.0);
  const int m = sim.add_body(ball);
  Recorder rec;
  rec.surface = surface;
  sim.add_observer(&rec);
  sim.watch_body(b);
  sim.initialize();
  const Vec3 p0 = sim.bodies().mass[b] * sim.bodies().velocity[b] + sim.bodies().mass[m] * sim.bodies().velocity[m];
  sim.run_until(0.03);
  ASSERT_FALSE(rec.touched_regions.empty());
  const TriangleMesh& mesh = sim.walls()[surface].mesh;
  for (int t : rec.touched_regions) EXPECT_EQ(mesh.region_names[mesh.region[t]], "contact_body");
  // The ball bounced back, the sensor was pushed down, and momentum is conserved.
  EXPECT_GT(sim.bodies().velocity[m].z(), 0.5);
  EXPECT_LT(sim.bodies().velocity[b].z(), -1e-3);
  const Vec3 p1 = sim.bodies().mass[b] * sim.bodies().velocity[b] + sim.bodies().mass[m] * sim.bodies().velocity[m];
  EXPECT_NEAR((p1 - p0).norm(), 0.0, 1e-9);
}

TEST(MeshBody, AWorkpieceDroppedIntoARunningSimulationJoinsIt) {
  Scene s;
  Simulation sim(s.materials, Settings());
  sim.add_body(solid_sphere(0.005, 2520.0, s.ceramic, Vec3(0.0, 0.0, 0.005)));
  const int plate = sim.add_wall(make_plate("plate", 0.3, 0.3, 0.0, 4, 4), s.pu);
  sim.initialize();
  sim.run_until(0.05);
  const TriangleMesh wp = load_stl(kRoot + "/meshes/workpiece_a.stl", {});
  const int b = add_mesh_body(sim, make_mesh_body(wp, s.materials.id("steel"), 5930.0, 0.001, Vec3(0.1, 0.0, 0.03)));
  sim.run_until(0.6);
  EXPECT_NEAR(sim.bodies().mass[b], 0.105, 1e-4);
  const double weight = (sim.bodies().mass[0] + sim.bodies().mass[b]) * 9.81;
  EXPECT_NEAR(-sim.wall_load(plate).z(), weight, 0.005 * weight);  // the bodies press down on it
  EXPECT_NEAR(sim.bodies().position[b].z(), 0.010, 0.001);  // resting on a 20 mm face
}

TEST(MeshBody, MediaLandOnTheSurfaceOfABodyThatJoinedTheRun) {
  Scene s;
  Simulation sim(s.materials, Settings());
  // Falls from 0.2 m onto the place where the workpiece is dropped at t = 0.05 s.
  const int m = sim.add_body(solid_sphere(0.005, 2520.0, s.ceramic, Vec3(0.1, 0.0, 0.2)));
  sim.add_wall(make_plate("plate", 0.3, 0.3, 0.0, 4, 4), s.pu);
  sim.initialize();
  sim.run_until(0.05);
  const TriangleMesh wp = load_stl(kRoot + "/meshes/workpiece_a.stl", {});
  add_mesh_body(sim, make_mesh_body(wp, s.materials.id("steel"), 5930.0, 0.001, Vec3(0.1, 0.0, 0.03)));
  // It bounces on the 20 mm high block (ceramic on steel: e = 0.95) and never falls through its
  // surface onto the plate.
  double lowest = 1.0;
  int bounces = 0;
  for (double t = 0.1; t < 0.8; t += 0.002) {
    const double vz = sim.bodies().velocity[m].z();
    sim.run_until(t);
    lowest = std::min(lowest, sim.bodies().position[m].z());
    if (vz < 0.0 && sim.bodies().velocity[m].z() > 0.0) ++bounces;
  }
  EXPECT_GT(lowest, 0.020 + 0.005 - 0.001);
  EXPECT_GE(bounces, 1);
}
