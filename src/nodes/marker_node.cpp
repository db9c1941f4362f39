// session_markers: turns a session's messages (live, or from `rosbag play`) into rviz markers on
// /markers (see README, "Looking at a session").
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <tf2_ros/transform_listener.h>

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

// Where to look for a mesh of /dem/layout that is not where the bag says (a bag recorded on
// another machine, or by an older version with relative paths): under ~mesh_root (the launch
// files set the package folder), as given or as meshes/<file name>.
std::string resolve_mesh(const std::string& file, const std::string& root) {
  namespace fs = std::filesystem;
  if (file.empty() || fs::exists(file) || root.empty()) return file;
  for (const fs::path& p : {fs::path(root) / file, fs::path(root) / "meshes" / fs::path(file).filename()})
    if (fs::exists(p)) return fs::absolute(p).lexically_normal().string();
  ROS_WARN_STREAM("session_markers: mesh " << file << " not found (nor under ~mesh_root " << root << ")");
  return file;
}

virtual_finishing::SceneLayout with_resolved_meshes(virtual_finishing::SceneLayout l, const std::string& root) {
  for (auto& f : l.wall_meshes) f = resolve_mesh(f, root);
  for (auto& f : l.piece_meshes) f = resolve_mesh(f, root);
  return l;
}

// sensor_markers puts the force text 7 cm along the sensor's +z, which points into the bed or the
// disc whenever the sensor lies on its side or upside down: float it that far above the sensor in
// the world (z up) instead, once /tf knows where the sensor is.
visualization_msgs::MarkerArray with_text_above(visualization_msgs::MarkerArray a, const tf2_ros::Buffer& tf) {
  for (auto& m : a.markers) {
    if (m.type != visualization_msgs::Marker::TEXT_VIEW_FACING || m.header.frame_id == "world") continue;
    try {
      const auto t = tf.lookupTransform("world", m.header.frame_id, ros::Time(0)).transform.translation;
      m.pose.position.x = t.x;
      m.pose.position.y = t.y;
      m.pose.position.z += t.z;
      m.header.frame_id = "world";
    } catch (const tf2::TransformException&) {
    }
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "session_markers");
  ros::NodeHandle nh, pnh("~");
  try {
    const double force_scale = vf::nodes::param_positive(pnh, "contact_force_scale", 2.0);
    const double threshold = vf::nodes::param_positive(pnh, "sensor_threshold", 0.3);
    const std::string mesh_root = vf::nodes::param_text(pnh, "mesh_root", "");
    tf2_ros::Buffer tf;
    tf2_ros::TransformListener tf_listener(tf);
    ros::Publisher scene = nh.advertise<visualization_msgs::MarkerArray>("/markers/scene", 1, true);
    ros::Publisher pub = nh.advertise<visualization_msgs::MarkerArray>("/markers", 50);
    MapMarkers maps(nh.advertise<visualization_msgs::MarkerArray>("/markers/maps", 10, true));
    auto on_layout = [&](const virtual_finishing::SceneLayout::ConstPtr& m) {
      scene.publish(vf::nodes::scene_markers(with_resolved_meshes(*m, mesh_root)));
    };
    auto on_samples = [&](const virtual_finishing::SensorSamples::ConstPtr& m) {
      pub.publish(with_text_above(vf::nodes::sensor_markers(*m, threshold), tf));
    };
    auto subs = std::vector<ros::Subscriber>{
        nh.subscribe<virtual_finishing::SceneLayout>("/dem/layout", 10, on_layout),
        nh.subscribe<virtual_finishing::MediaState>(
            "/dem/media", 2,
            [&](const virtual_finishing::MediaState::ConstPtr& m) { pub.publish(vf::nodes::media_markers(*m)); }),
        nh.subscribe<virtual_finishing::ContactEvents>("/dem/contacts", 10,
                                                       [&](const virtual_finishing::ContactEvents::ConstPtr& m) {
                                                         pub.publish(vf::nodes::contact_markers(*m, force_scale));
                                                       }),
        nh.subscribe<virtual_finishing::SensorSamples>("/sensor/samples", 10, on_samples),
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
