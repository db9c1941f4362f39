// dem_simulator: runs one experiment config and publishes what happens in it (see README,
// "Nodes"). It owns simulated time: /clock advances as the simulation does.
#include <atomic>
#include <chrono>
#include <thread>

#include <ros/ros.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include "node_params.hpp"
#include "outlets.hpp"
#include "sim_recorder.hpp"
#include "virtual_finishing/sensor/sensor_config.hpp"

namespace {

using vf::nodes::LiveOut;

struct StopRequested {};

// The recorder plus the session controls: pause, step one media frame, stop.
class ControlledRecorder : public vf::nodes::SimRecorder<LiveOut> {
 public:
  using SimRecorder::SimRecorder;
  std::atomic<bool> paused{false}, stop{false};
  std::atomic<int> steps{0};

  void write(const vf::dem::Simulation& sim) override {
    SimRecorder::write(sim);
    const double t = session_time(sim);
    if (t >= step_until_) {
      step_until_ = 0.0;
      if (paused && steps == 0) {
        const auto wait_start = std::chrono::steady_clock::now();
        while (paused && steps == 0 && !stop && ros::ok()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        idle_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - wait_start).count();
      }
      if (paused && steps > 0) {
        --steps;
        step_until_ = t + periods().media;
      }
    }
    if (must_throw()) {
      finish(sim);
      throw StopRequested{};
    }
  }

  double idle_seconds() const override { return idle_; }

 private:
  double step_until_ = 0.0;   // s, session time up to which a step request runs
  double idle_ = 0.0;         // s, wall-clock time spent paused
  // SimRecorder::stop_requested: a machine run ends itself, any other run is stopped by the throw above.
  bool stop_wanted() const override { return stop || !ros::ok(); }
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "dem_simulator");
  ros::NodeHandle nh, pnh("~");
  try {
    ros::param::set("/use_sim_time", true);
    const std::string config = vf::nodes::param_text(pnh, "config");
    const std::string out_dir = vf::nodes::param_text(pnh, "output_dir", "");
    vf::nodes::RecorderPeriods periods;
    periods.clock = vf::nodes::param_positive(pnh, "clock_period", periods.clock);
    periods.media = vf::nodes::param_positive(pnh, "media_period", periods.media);
    periods.contact_slice = vf::nodes::param_positive(pnh, "contact_slice", periods.contact_slice);
    std::vector<std::string> overrides = vf::nodes::param_overrides(pnh, "set");
    const vf::sensor::SensorConfig sensor = vf::nodes::sensor_config(vf::nodes::param_text(pnh, "sensor_config"),
                                                                     vf::nodes::param_overrides(pnh, "sensor_set"));
    periods.load_sample = 1.0 / sensor.sample_rate_hz;
    periods.load_region = sensor.contact_region;
    overrides.push_back(periods.frame_period_override());
    const double wait = vf::nodes::param_positive(pnh, "subscriber_wait", 5.0);

    LiveOut out(nh, 100000);
    out.advertise<rosgraph_msgs::Clock>("/clock");
    out.advertise<virtual_finishing::SceneLayout>("/dem/layout", true);
    out.advertise<virtual_finishing::MediaState>("/dem/media");
    out.advertise<tf2_msgs::TFMessage>("/tf");
    out.advertise<virtual_finishing::ContactEvents>("/dem/contacts");
    out.advertise<virtual_finishing::SurfaceLoad>("/dem/surface_load");
    ControlledRecorder recorder(out, periods);
    recorder.set_experiment(vf::dem::YamlReader::open(config, overrides).text("experiment"));
    recorder.paused = vf::nodes::param_flag(pnh, "start_paused", false);

    ros::ServiceServer pause = pnh.advertiseService<std_srvs::SetBool::Request, std_srvs::SetBool::Response>(
        "pause", [&](std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
          recorder.paused = static_cast<bool>(req.data);
          res.success = true;
          res.message = req.data ? "paused" : "running";
          return true;
        });
    ros::ServiceServer step = pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        "step", [&](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
          res.success = recorder.paused;
          if (recorder.paused) ++recorder.steps;
          res.message = recorder.paused ? "advancing one media frame" : "not paused: nothing to step";
          return true;
        });
    ros::ServiceServer stop = pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
        "stop", [&](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
          recorder.stop = true;
          res.success = true;
          res.message = "stopping at the next frame (a settling fill settles first)";
          return true;
        });
    ros::AsyncSpinner spinner(1);
    spinner.start();

    // The sensor and predictor nodes and the recorder should hear the run from its start.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait);
    while (ros::ok() && std::chrono::steady_clock::now() < deadline &&
           (out.subscribers("/dem/surface_load") == 0 || out.subscribers("/dem/contacts") == 0))
      std::this_thread::sleep_for(std::chrono::milliseconds(50));

    vf::experiments::ExperimentResult r;
    int status = 0;
    try {
      r = vf::experiments::run_experiment(config, out_dir, &recorder, [](const std::string& line) {
        ROS_INFO_STREAM("dem: " << line);
      }, overrides);
      if (recorder.stopped())
        ROS_WARN_STREAM("experiment " << r.experiment << " stopped on request; its results cover the time run\n"
                                      << vf::experiments::format_result(r));
      else
        ROS_INFO_STREAM("experiment " << r.experiment << " done\n" << vf::experiments::format_result(r));
      for (const std::string& f : r.files) ROS_INFO_STREAM("  wrote " << f);
    } catch (const StopRequested&) {
      ROS_WARN("dem_simulator: stopped before the end of the experiment");
    } catch (const vf::experiments::UnstableRun& e) {
      ROS_FATAL_STREAM("dem_simulator: " << e.what() << "\nthe results cover the time run until then\n"
                                         << vf::experiments::format_result(e.result));
      for (const std::string& f : e.result.files) ROS_INFO_STREAM("  wrote " << f);
      status = 3;
    }
    // Let subscribers take the last messages before this node (required in the launch files) ends the session.
    ros::WallDuration(vf::nodes::param_positive(pnh, "linger", 2.0)).sleep();
    return status;
  } catch (const vf::dem::ConfigError& e) {
    ROS_FATAL_STREAM("dem_simulator: " << e.what());
    return 1;
  } catch (const vf::dem::InstabilityError& e) {
    ROS_FATAL_STREAM("dem_simulator: " << e.what());
    return 3;
  }
}
