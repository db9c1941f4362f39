// Every conversion between the ROS-free core and ROS messages, in one place.
#pragma once

#include <string>
#include <vector>

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Vector3.h>
#include <ros/time.h>
#include <tf2_msgs/TFMessage.h>

#include "virtual_finishing/ContactEvents.h"
#include "virtual_finishing/MediaState.h"
#include "virtual_finishing/SceneLayout.h"
#include "virtual_finishing/SensorContacts.h"
#include "virtual_finishing/SensorSamples.h"
#include "virtual_finishing/SensorSummary.h"
#include "virtual_finishing/SurfaceLoad.h"
#include "virtual_finishing/SurfaceMap.h"
#include "virtual_finishing/dem/simulation.hpp"
#include "virtual_finishing/experiments/contact_stream.hpp"
#include "virtual_finishing/experiments/run_layout.hpp"
#include "virtual_finishing/predict/intensity_map.hpp"
#include "virtual_finishing/sensor/event_detector.hpp"
#include "virtual_finishing/sensor/measurement_series.hpp"

namespace vf::nodes {

// Simulated time t as a ROS stamp. Stamps start 1 ns after zero: ROS tools read a zero stamp
// as "no time", and rosbag refuses it.
ros::Time sim_stamp(double t);
double sim_seconds(const ros::Time& stamp);

geometry_msgs::Point to_point(const dem::Vec3& v);
geometry_msgs::Vector3 to_vector(const dem::Vec3& v);
dem::Vec3 from_point(const geometry_msgs::Point& p);

virtual_finishing::SceneLayout to_msg(const experiments::RunLayout& layout, const std::string& experiment, double t);
virtual_finishing::MediaState media_state(const dem::Simulation& sim, const experiments::RunLayout& layout, double t);
// tf of the moving machine walls (disc) and of every piece, parent world.
tf2_msgs::TFMessage frame_transforms(const dem::Simulation& sim, const experiments::RunLayout& layout, double t);

virtual_finishing::ContactEvents to_msg(const std::vector<experiments::PieceContact>& contacts,
                                        const experiments::RunLayout& layout, double slice_start, double t);
virtual_finishing::SurfaceLoad to_msg(const experiments::RegionLoad& load, const experiments::RunLayout& layout,
                                      double time_offset);

virtual_finishing::SensorSamples to_msg(double first_sample_time, double sample_rate, double newton_per_count,
                                        const std::vector<std::uint16_t>& counts);
virtual_finishing::SensorContacts to_msg(const std::vector<sensor::SensorEvent>& events, double t_analysed);
virtual_finishing::SensorSummary to_msg(const sensor::MeasurementSummary& s, double t_end);

predict::SurfaceContact from_msg(const virtual_finishing::ContactEvent& e);
virtual_finishing::SurfaceMap to_msg(const predict::IntensityMap& map, const std::string& frame, double interval,
                                     double t);

}  // namespace vf::nodes
