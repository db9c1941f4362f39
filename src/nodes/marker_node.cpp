// session_markers: turns a session's messages (live, or from `rosbag play`) into rviz markers on
// /markers (see README, "Looking at a session").
#include <map>
#include <string>

#include <ros/ros.h>

#include "markers.hpp"
#include "node_params.hpp"

namespace {

// /markers/maps is latched, and a latched topic keeps only the last message: the maps of several
// pieces and regions would hide each other from a late subscriber (rviz started after the bag).
// Keep the latest marker per namespace and publish all of them each time one changes.
class MapMarkers {
 public:
  explicit MapMarkers(ros::Publisher pub) : pub_(std::move(pub)) {}
  void add(const visualization_msgs::MarkerArray& a) {
    for (const auto& m : a.markers) latest_[m.ns] = m;
    visualization_msgs::MarkerArray all;
    for (const auto& [ns, m] : latest_) all.markers.push_back(m);
    pub_.publish(all);
  }

 private:
  ros::Publisher pub_;
  std::map<std::string, visualization_msgs::Marker> latest_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "session_markers");
  ros::NodeHandle nh, pnh("~");
  try {
    const double force_scale = vf::nodes::param_positive(pnh, "contact_force_scale", 2.0);
    const double threshold = vf::nodes::param_positive(pnh, "sensor_threshold", 0.3);
    ros::Publisher scene = nh.advertise<visualization_msgs::MarkerArray>("/markers/scene", 1, true);
    ros::Publisher pub = nh.advertise<visualization_msgs::MarkerArray>("/markers", 50);
    MapMarkers maps(nh.advertise<visualization_msgs::MarkerArray>("/markers/maps", 10, true));
    auto subs = std::vector<ros::Subscriber>{
        nh.subscribe<virtual_finishing::SceneLayout>(
            "/dem/layout", 10,
            [&](const virtual_finishing::SceneLayout::ConstPtr& m) { scene.publish(vf::nodes::scene_markers(*m)); }),
        nh.subscribe<virtual_finishing::MediaState>(
            "/dem/media", 2,
            [&](const virtual_finishing::MediaState::ConstPtr& m) { pub.publish(vf::nodes::media_markers(*m)); }),
        nh.subscribe<virtual_finishing::ContactEvents>("/dem/contacts", 10,
                                                       [&](const virtual_finishing::ContactEvents::ConstPtr& m) {
                                                         pub.publish(vf::nodes::contact_markers(*m, force_scale));
                                                       }),
        nh.subscribe<virtual_finishing::SensorSamples>("/sensor/samples", 10,
                                                       [&](const virtual_finishing::SensorSamples::ConstPtr& m) {
                                                         pub.publish(vf::nodes::sensor_markers(*m, threshold));
                                                       }),
        nh.subscribe<virtual_finishing::SurfaceMap>(
            "/predictor/maps", 10,
            [&](const virtual_finishing::SurfaceMap::ConstPtr& m) { maps.add(vf::nodes::map_markers(*m)); }),
    };
    ros::spin();
    return 0;
  } catch (const vf::dem::ConfigError& e) {
    ROS_FATAL_STREAM("session_markers: " << e.what());
    return 1;
  }
}
