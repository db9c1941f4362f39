// roughness_predictor: contact intensity I_c and predicted dRa on the workpieces' surfaces
// (SPEC 9) from the contacts the simulator reports (see README, "Nodes").
#include <ros/ros.h>

#include "node_params.hpp"
#include "outlets.hpp"
#include "predictor_pipeline.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "roughness_predictor");
  ros::NodeHandle nh, pnh("~");
  try {
    const vf::predict::PredictorConfig config =
        vf::predict::load_predictor_config(vf::nodes::param_text(pnh, "predictor_config"));
    vf::nodes::PredictorPipeline pipeline(config, vf::nodes::param_text(pnh, "output_dir", ""),
                                          vf::nodes::param_positive(pnh, "publish_period", 0.1));
    vf::nodes::LiveOut out(nh, 100);
    out.advertise<virtual_finishing::SurfaceMap>("/predictor/maps", true);
    ros::Subscriber layout = nh.subscribe<virtual_finishing::SceneLayout>(
        "/dem/layout", 10, [&](const virtual_finishing::SceneLayout::ConstPtr& m) { pipeline.on_layout(*m); });
    ros::Subscriber contacts = nh.subscribe<virtual_finishing::ContactEvents>(
        "/dem/contacts", 100000, [&](const virtual_finishing::ContactEvents::ConstPtr& m) { pipeline.on_contacts(*m, out); });
    ros::spin();
    pipeline.publish(out);
    for (const std::string& f : pipeline.profile_files()) ROS_INFO_STREAM("roughness_predictor: profile " << f);
    return 0;
  } catch (const vf::dem::ConfigError& e) {
    ROS_FATAL_STREAM("roughness_predictor: " << e.what());
    return 1;
  }
}
