#include "conversions.hpp"

#include <filesystem>

#include <geometry_msgs/TransformStamped.h>

namespace vf::nodes {

using namespace vf::dem;
using experiments::RunLayout;

ros::Time sim_stamp(double t) { return ros::Time(t + 1e-9); }
double sim_seconds(const ros::Time& stamp) { return stamp.toSec() - 1e-9; }

geometry_msgs::Point to_point(const Vec3& v) {
  geometry_msgs::Point p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}

geometry_msgs::Vector3 to_vector(const Vec3& v) {
  geometry_msgs::Vector3 p;
  p.x = v.x();
  p.y = v.y();
  p.z = v.z();
  return p;
}

Vec3 from_point(const geometry_msgs::Point& p) { return Vec3(p.x, p.y, p.z); }

namespace {

geometry_msgs::Quaternion to_quaternion(const Quat& q) {
  geometry_msgs::Quaternion m;
  m.w = q.w();
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  return m;
}

geometry_msgs::TransformStamped transform(const std::string& child, const Vec3& origin, const Quat& q, double t) {
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = sim_stamp(t);
  tf.header.frame_id = "world";
  tf.child_frame_id = child;
  tf.transform.translation = to_vector(origin);
  tf.transform.rotation = to_quaternion(q);
  return tf;
}

}  // namespace

namespace {

// Bags are read by other processes (nodes started in ~/.ros, replays elsewhere): absolute paths.
std::string absolute(const std::string& file) {
  return file.empty() ? file : std::filesystem::absolute(file).lexically_normal().string();
}

}  // namespace

virtual_finishing::SceneLayout to_msg(const RunLayout& layout, const std::string& experiment, double t) {
  virtual_finishing::SceneLayout m;
  m.header.stamp = sim_stamp(t);
  m.header.frame_id = "world";
  m.experiment = experiment;
  for (const auto& g : layout.media) m.media_types.push_back(g.name);
  for (const auto& p : layout.pieces) {
    m.piece_frames.push_back(p.frame);
    m.piece_types.push_back(p.type);
    m.piece_meshes.push_back(absolute(p.mesh_file));
  }
  for (const auto& w : layout.walls) {
    m.wall_frames.push_back(w.frame);
    m.wall_meshes.push_back(absolute(w.mesh_file));
  }
  return m;
}

virtual_finishing::MediaState media_state(const Simulation& sim, const RunLayout& layout, double t) {
  virtual_finishing::MediaState m;
  m.header.stamp = sim_stamp(t);
  m.header.frame_id = "world";
  const BodyStore& b = sim.bodies();
  std::vector<std::size_t> first_pose;  // per group, where its bodies start in poses
  for (std::size_t g = 0; g < layout.media.size(); ++g) {
    const experiments::MediaGroup& group = layout.media[g];
    first_pose.push_back(m.poses.size());
    m.type_names.push_back(group.name);
    m.type_sizes.push_back(group.display_diameter);
    // While pouring, not all bodies of a group are in yet. By id: a body keeps its place in the
    // message while the engine re-sorts it in memory.
    const int end = std::min(group.first_body + group.count, b.size());
    for (int id = group.first_body; id < end; ++id) {
      const int i = sim.body_index(id);
      m.type.push_back(static_cast<std::uint8_t>(g));
      geometry_msgs::Pose p;
      p.position = to_point(b.position[i]);
      p.orientation = to_quaternion(b.orientation[i]);
      m.poses.push_back(p);
    }
  }
  for (int id : sim.lost_body_ids())
    for (std::size_t g = 0; g < layout.media.size(); ++g)
      if (layout.media[g].holds(id))
        m.lost.push_back(static_cast<std::uint32_t>(first_pose[g] + (id - layout.media[g].first_body)));
  return m;
}

tf2_msgs::TFMessage frame_transforms(const Simulation& sim, const RunLayout& layout, double t) {
  tf2_msgs::TFMessage m;
  for (const experiments::WallInfo& w : layout.walls) {
    if (w.frame == "world") continue;
    const WallPose pose = WallPose::of_motion(sim.walls()[w.wall].motion, sim.time());
    m.transforms.push_back(transform(w.frame, pose.translation, Quat(pose.rotation), t));
  }
  for (const experiments::PieceInfo& p : layout.pieces)
    m.transforms.push_back(transform(p.frame, experiments::piece_origin(sim, p), experiments::piece_orientation(sim, p), t));
  return m;
}

virtual_finishing::ContactEvents to_msg(const std::vector<experiments::PieceContact>& contacts, const RunLayout& layout,
                                        double slice_start, double t) {
  virtual_finishing::ContactEvents m;
  m.header.stamp = sim_stamp(t);
  m.header.frame_id = "world";
  m.slice_start = slice_start;
  for (const experiments::PieceContact& c : contacts) {
    virtual_finishing::ContactEvent e;
    e.body_frame = layout.pieces[c.piece].frame;
    e.region = c.region;
    e.media_type = c.media_type;
    e.start_time = c.start_time;
    e.duration = c.duration;
    e.point = to_point(c.point);
    e.normal = to_vector(c.normal);
    e.peak_normal_force = c.peak_normal_force;
    e.tangential_force = to_vector(c.tangential_force);
    e.slip_velocity = to_vector(c.slip_velocity);
    e.work_loading = c.work_loading;
    e.work_total = c.work_total;
    e.work_sliding = c.work_sliding;
    m.events.push_back(e);
  }
  return m;
}

virtual_finishing::SurfaceLoad to_msg(const experiments::RegionLoad& load, const RunLayout& layout, double time_offset) {
  virtual_finishing::SurfaceLoad m;
  m.header.stamp = sim_stamp(time_offset + load.start_time);
  m.header.frame_id = layout.pieces[load.piece].frame;
  m.region = load.region;
  m.sample_period = load.period;
  m.normal_force = load.force;
  m.contacts = load.contacts;
  return m;
}

virtual_finishing::SensorSamples to_msg(double first_sample_time, double sample_rate, double newton_per_count,
                                        const std::vector<std::uint16_t>& counts) {
  virtual_finishing::SensorSamples m;
  m.header.stamp = sim_stamp(first_sample_time);
  m.header.frame_id = "sensor";
  m.sample_rate = sample_rate;
  m.newton_per_count = newton_per_count;
  m.counts = counts;
  return m;
}

virtual_finishing::SensorContacts to_msg(const std::vector<sensor::SensorEvent>& events, double t_analysed) {
  virtual_finishing::SensorContacts m;
  m.header.stamp = sim_stamp(t_analysed);
  m.header.frame_id = "sensor";
  for (const sensor::SensorEvent& e : events) {
    virtual_finishing::SensorContact c;
    c.start_time = e.start_time;
    c.duration = e.duration;
    c.peak_force = e.peak_force;
    c.impulse = e.impulse;
    m.contacts.push_back(c);
  }
  return m;
}

virtual_finishing::SensorSummary to_msg(const sensor::MeasurementSummary& s, double t_end) {
  virtual_finishing::SensorSummary m;
  m.header.stamp = sim_stamp(t_end);
  m.header.frame_id = "sensor";
  m.measurement = s.measurement;
  m.repetitions = s.repetitions;
  m.measurement_duration = s.measurement_duration;
  m.contacts = s.contacts;
  m.mean_force = s.mean_force;
  m.contact_frequency = s.contact_frequency;
  m.mean_force_mean = s.mean_force_mean;
  m.mean_force_std = s.mean_force_std;
  m.contact_frequency_mean = s.contact_frequency_mean;
  m.contact_frequency_std = s.contact_frequency_std;
  m.complete = s.complete;
  return m;
}

predict::SurfaceContact from_msg(const virtual_finishing::ContactEvent& e) {
  predict::SurfaceContact c;
  c.region = e.region;
  c.point = from_point(e.point);
  c.work_loading = e.work_loading;
  c.work_total = e.work_total;
  c.work_sliding = e.work_sliding;
  c.start_time = e.start_time;
  c.duration = e.duration;
  return c;
}

virtual_finishing::SurfaceMap to_msg(const predict::IntensityMap& map, const std::string& frame, double interval,
                                     double t) {
  const predict::SurfaceGrid& g = map.grid();
  virtual_finishing::SurfaceMap m;
  m.header.stamp = sim_stamp(t);
  m.header.frame_id = frame;
  m.region = map.grid().region();
  m.origin.position = to_point(g.origin());
  Eigen::Matrix3d axes;
  axes.col(0) = g.u_axis();
  axes.col(1) = g.v_axis();
  axes.col(2) = g.normal();
  m.origin.orientation = to_quaternion(Quat(axes));
  m.cell_size = g.cell_size();
  m.columns = g.columns();
  m.rows = g.rows();
  m.interval = interval;
  auto layer = [&m](const std::string& name, const std::string& unit, std::vector<double> values) {
    virtual_finishing::MapLayer l;
    l.name = name;
    l.unit = unit;
    l.values = std::move(values);
    m.layers.push_back(std::move(l));
  };
  std::vector<double> area;
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.columns(); ++c) area.push_back(g.cell_area(c, r));
  layer("area", "m^2", area);
  layer("work", "J", map.work());
  const std::vector<long> n = map.contacts();
  layer("contacts", "-", std::vector<double>(n.begin(), n.end()));
  layer("intensity", "W/m^2", map.intensity(interval));
  layer("dRa", "%", map.dra_percent(interval));
  return m;
}

}  // namespace vf::nodes
