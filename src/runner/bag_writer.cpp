#include "bag_writer.hpp"

#include <geometry_msgs/PoseArray.h>
#include <rosgraph_msgs/Clock.h>

namespace vf::runner {

BagWriter::BagWriter(const std::string& path) {
  bag_.open(path, rosbag::bagmode::Write);
  bag_.setCompression(rosbag::compression::LZ4);
  open_ = true;
}

BagWriter::~BagWriter() { close(); }

void BagWriter::close() {
  if (open_) bag_.close();
  open_ = false;
}

void BagWriter::write(const dem::Simulation& sim) {
  // A zero stamp reads as "no time" to ROS tools, so simulated time t is stamped as t + 1 ns.
  const ros::Time stamp(sim.time() + 1e-9);
  rosgraph_msgs::Clock clock;
  clock.clock = stamp;
  bag_.write("/clock", stamp, clock);

  geometry_msgs::PoseArray poses;
  poses.header.stamp = stamp;
  poses.header.frame_id = "world";
  poses.header.seq = frames_;
  const dem::BodyStore& b = sim.bodies();
  poses.poses.resize(b.size());
  for (int i = 0; i < b.size(); ++i) {
    geometry_msgs::Pose& p = poses.poses[i];
    p.position.x = b.position[i].x();
    p.position.y = b.position[i].y();
    p.position.z = b.position[i].z();
    p.orientation.w = b.orientation[i].w();
    p.orientation.x = b.orientation[i].x();
    p.orientation.y = b.orientation[i].y();
    p.orientation.z = b.orientation[i].z();
  }
  bag_.write("/media/poses", stamp, poses);
  ++frames_;
}

}  // namespace vf::runner
