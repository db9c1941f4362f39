// What the ROS side says of the media (conversions.cpp, markers.cpp): a body thrown out of the
// machine is named in MediaState.lost, by its place in the message, and not drawn.
#include <gtest/gtest.h>

#include <memory>

#include "../src/nodes/conversions.hpp"
#include "../src/nodes/markers.hpp"
#include "virtual_finishing/dem/materials.hpp"
#include "virtual_finishing/dem/mesh.hpp"
#include "virtual_finishing/dem/simulation.hpp"

using namespace vf::dem;

namespace {

constexpr double kRadius = 0.005;    // m
constexpr double kDensity = 2520.0;  // kg/m^3

// A machine of one floor plate, 0.1 m square at z = 0, a sphere on it that is no medium (body 0,
// so that a medium's place in the message differs from its id) and two media groups: in each,
// the first rests on the plate and the second is released beside it, falls past it and is
// lost. Group a's is released higher, so it is lost second; group b's third body has not joined
// yet (as while pouring).
struct PlateRun {
  MaterialTable materials;
  std::unique_ptr<Simulation> sim;
  vf::experiments::RunLayout layout;
};

PlateRun plate_run() {
  PlateRun r;
  const int ceramic = r.materials.add({"ceramic", kDensity, 77e9, 0.19});
  const int plate = r.materials.add({"polyurethane", 1250, 0.1e9, 0.45});
  r.materials.set_pair(ceramic, ceramic, {0.41, 0.72, 0.0, 100.0});
  r.materials.set_pair(ceramic, plate, {0.93, 0.76, 0.0, 0.0});
  Settings s;
  s.threads = 1;
  s.loss_depth = 0.05;
  r.sim = std::make_unique<Simulation>(r.materials, s);
  const double h = 0.05;
  r.sim->add_wall(make_mesh("plate", {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}}, {{0, 1, 2}, {0, 2, 3}}), plate);
  r.sim->add_body(solid_sphere(kRadius, kDensity, ceramic, Vec3(0, 0.03, kRadius)));
  r.sim->add_body(solid_sphere(kRadius, kDensity, ceramic, Vec3(-0.02, 0, kRadius)));
  r.sim->add_body(solid_sphere(kRadius, kDensity, ceramic, Vec3(0.2, 0, 0.3)));
  r.sim->add_body(solid_sphere(kRadius, kDensity, ceramic, Vec3(0.02, 0, kRadius)));
  r.sim->add_body(solid_sphere(kRadius, kDensity, ceramic, Vec3(-0.2, 0, 0.05)));
  r.layout.media = {{"a", 2 * kRadius, 1, 2}, {"b", 2 * kRadius, 3, 3}};
  r.sim->initialize();
  return r;
}

}  // namespace

TEST(MediaMessage, LostMediaAreNamedInTheOrderLostAndLeftOutOfTheMarkers) {
  PlateRun r = plate_run();
  r.sim->run_until(0.5);
  ASSERT_EQ(r.sim->lost_body_ids(), (std::vector<int>{4, 2}));

  const virtual_finishing::MediaState m = vf::nodes::media_state(*r.sim, r.layout, r.sim->time());
  ASSERT_EQ(m.poses.size(), 4u);
  EXPECT_EQ(m.lost, (std::vector<std::uint32_t>{3, 1}));
  EXPECT_LT(m.poses[1].position.z, -0.05);  // their poses are where they were frozen
  EXPECT_LT(m.poses[3].position.z, -0.05);

  const visualization_msgs::MarkerArray drawn = vf::nodes::media_markers(m);
  ASSERT_EQ(drawn.markers.size(), 2u);
  for (const auto& group : drawn.markers) {
    ASSERT_EQ(group.points.size(), 1u) << group.id;
    EXPECT_NEAR(group.points[0].z, kRadius, 0.5 * kRadius) << "the sphere on the plate";
  }
}

TEST(MediaMessage, BeforeAnyLossEveryBodyIsDrawn) {
  PlateRun r = plate_run();
  r.sim->run_until(0.05);
  const virtual_finishing::MediaState m = vf::nodes::media_state(*r.sim, r.layout, r.sim->time());
  EXPECT_TRUE(m.lost.empty());
  const visualization_msgs::MarkerArray drawn = vf::nodes::media_markers(m);
  ASSERT_EQ(drawn.markers.size(), 2u);
  for (const auto& group : drawn.markers) EXPECT_EQ(group.points.size(), 2u);
}
