// force_sensor: the wireless force measuring system (SPEC 7) on the load that the simulator
// reports for the sensor's contact body (see README, "Nodes").
#include <ros/ros.h>

#include "node_params.hpp"
#include "outlets.hpp"
#include "sensor_pipeline.hpp"

namespace {
std::size_t reported_ = 0;  // summaries already logged
}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "force_sensor");
  ros::NodeHandle nh, pnh("~");
  try {
    const vf::sensor::SensorConfig config =
        vf::nodes::sensor_config(vf::nodes::param_text(pnh, "sensor_config"), vf::nodes::param_overrides(pnh, "set"));
    vf::nodes::SensorPipeline pipeline(config, vf::nodes::param_text(pnh, "output_dir", ""),
                                       vf::nodes::param_text(pnh, "sensor_frame", "sensor"));
    vf::nodes::LiveOut out(nh, 10000);
    out.advertise<virtual_finishing::SensorSamples>("/sensor/samples");
    out.advertise<virtual_finishing::SensorContacts>("/sensor/contacts");
    out.advertise<virtual_finishing::SensorSummary>("/sensor/summary", true);
    // A large queue: the simulator does not wait, and a dropped batch would be a gap in the signal.
    ros::Subscriber sub = nh.subscribe<virtual_finishing::SurfaceLoad>(
        "/dem/surface_load", 100000, [&](const virtual_finishing::SurfaceLoad::ConstPtr& m) {
          pipeline.on_load(*m, out);
          for (; reported_ < pipeline.summaries().size(); ++reported_) {
            const vf::sensor::MeasurementSummary& s = pipeline.summaries()[reported_];
            ROS_INFO("force_sensor: measurement %d/%d: %ld contacts, mean force %.4f N, %.2f Hz (so far %.4f +- %.4f N)",
                     s.measurement, s.repetitions, s.contacts, s.mean_force, s.contact_frequency, s.mean_force_mean,
                     s.mean_force_std);
          }
        });
    ros::spin();
    pipeline.finish(out);
    if (!pipeline.log_file().empty())
      ROS_INFO_STREAM("force_sensor: SD log " << pipeline.log_file() << ", summaries " << pipeline.summary_file());
    return 0;
  } catch (const vf::dem::ConfigError& e) {
    ROS_FATAL_STREAM("force_sensor: " << e.what());
    return 1;
  }
}
