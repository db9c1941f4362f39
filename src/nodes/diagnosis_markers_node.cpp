// diagnosis_markers: shows a diagnosis (vf_diagnose's DIR/regions.yaml) in rviz on the latched
// topic /diagnosis/markers: the located dRa intervals on the measured face of ~workpiece_frame, the
// force findings above ~sensor_frame, the verdict. Parameters: ~regions (file, required),
// ~setting (default: the first setting in the file), ~workpiece_frame (workpiece_0),
// ~sensor_frame (sensor).
#include <ros/ros.h>

#include "markers.hpp"
#include "node_params.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "diagnosis_markers");
  ros::NodeHandle nh, pnh("~");
  try {
    const auto d = vf::diagnose::read_located_regions(vf::nodes::param_text(pnh, "regions"));
    std::string setting = vf::nodes::param_text(pnh, "setting", "");
    if (setting.empty() && !d.regions.empty()) setting = d.regions.front().setting;
    ros::Publisher pub = nh.advertise<visualization_msgs::MarkerArray>("/diagnosis/markers", 1, true);
    pub.publish(vf::nodes::diagnosis_markers(d, setting, vf::nodes::param_text(pnh, "workpiece_frame", "workpiece_0"),
                                             vf::nodes::param_text(pnh, "sensor_frame", "sensor")));
    for (const std::string& f : d.findings) ROS_INFO_STREAM("diagnosis: " << f);
    ros::spin();
    return 0;
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("diagnosis_markers: " << e.what());
    return 1;
  }
}
