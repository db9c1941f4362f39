#include "markers.hpp"

#include <algorithm>
#include <cstdio>

#include <Eigen/Geometry>

namespace vf::nodes {

namespace {

using visualization_msgs::Marker;

std_msgs::ColorRGBA rgba(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

// Blue (0) -> green -> yellow -> red (1).
std_msgs::ColorRGBA heat(double x) {
  x = std::clamp(x, 0.0, 1.0);
  if (x < 1.0 / 3.0) return rgba(0.0f, static_cast<float>(3.0 * x), static_cast<float>(1.0 - 3.0 * x));
  if (x < 2.0 / 3.0) return rgba(static_cast<float>(3.0 * x - 1.0), 1.0f, 0.0f);
  return rgba(1.0f, static_cast<float>(3.0 - 3.0 * x), 0.0f);
}

Marker base(const std::string& frame, const ros::Time& stamp, const std::string& ns, int id, int type) {
  Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = Marker::ADD;
  m.pose.orientation.w = 1.0;
  return m;
}

Marker mesh(const std::string& frame, const std::string& ns, int id, const std::string& file, std_msgs::ColorRGBA c) {
  Marker m = base(frame, ros::Time(0), ns, id, Marker::MESH_RESOURCE);
  m.mesh_resource = "file://" + file;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.color = c;
  m.frame_locked = true;
  return m;
}

}  // namespace

visualization_msgs::MarkerArray scene_markers(const virtual_finishing::SceneLayout& layout) {
  visualization_msgs::MarkerArray a;
  for (std::size_t w = 0; w < layout.wall_meshes.size(); ++w) {
    if (layout.wall_meshes[w].empty()) continue;
    const bool moving = layout.wall_frames[w] != "world";
    a.markers.push_back(mesh(layout.wall_frames[w], "machine", static_cast<int>(w), layout.wall_meshes[w],
                             moving ? rgba(0.35f, 0.35f, 0.4f, 1.0f) : rgba(0.6f, 0.6f, 0.65f, 0.25f)));
  }
  for (std::size_t k = 0; k < layout.piece_meshes.size(); ++k) {
    const bool sensor = layout.piece_types[k] == "sensor";
    a.markers.push_back(mesh(layout.piece_frames[k], "pieces", static_cast<int>(k), layout.piece_meshes[k],
                             sensor ? rgba(0.55f, 0.6f, 0.75f) : rgba(0.85f, 0.55f, 0.2f)));
  }
  return a;
}

visualization_msgs::MarkerArray media_markers(const virtual_finishing::MediaState& media) {
  static const std_msgs::ColorRGBA colours[] = {rgba(0.9f, 0.9f, 0.85f), rgba(0.55f, 0.75f, 0.9f),
                                                rgba(0.9f, 0.7f, 0.5f)};
  // Media thrown out of the machine lie frozen below it, outside the bowl: not drawn. (A lost
  // piece still is, where its tf frame says: it is what the session is about.)
  std::vector<bool> lost(media.poses.size(), false);
  for (std::uint32_t i : media.lost)
    if (i < lost.size()) lost[i] = true;
  visualization_msgs::MarkerArray a;
  for (std::size_t t = 0; t < media.type_names.size(); ++t) {
    Marker m = base(media.header.frame_id, media.header.stamp, "media", static_cast<int>(t), Marker::SPHERE_LIST);
    m.scale.x = m.scale.y = m.scale.z = media.type_sizes[t];
    m.color = colours[t % 3];
    for (std::size_t i = 0; i < media.poses.size(); ++i)
      if (media.type[i] == t && !lost[i]) m.points.push_back(media.poses[i].position);
    a.markers.push_back(std::move(m));
  }
  return a;
}

visualization_msgs::MarkerArray contact_markers(const virtual_finishing::ContactEvents& contacts, double force_scale) {
  visualization_msgs::MarkerArray a;
  std::vector<std::string> frames;
  for (const auto& e : contacts.events)
    if (std::find(frames.begin(), frames.end(), e.body_frame) == frames.end()) frames.push_back(e.body_frame);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    Marker m = base(frames[f], contacts.header.stamp, "contacts/" + frames[f], 0, Marker::SPHERE_LIST);
    m.scale.x = m.scale.y = m.scale.z = 0.0015;
    m.color = rgba(1, 1, 1);
    m.lifetime = ros::Duration(0.05);
    for (const auto& e : contacts.events) {
      if (e.body_frame != frames[f]) continue;
      m.points.push_back(e.point);
      m.colors.push_back(heat(e.peak_normal_force / force_scale));
    }
    a.markers.push_back(std::move(m));
  }
  return a;
}

visualization_msgs::MarkerArray sensor_markers(const virtual_finishing::SensorSamples& samples, double threshold) {
  visualization_msgs::MarkerArray a;
  const std::uint16_t peak = samples.counts.empty() ? 0 : *std::max_element(samples.counts.begin(), samples.counts.end());
  const double force = peak * samples.newton_per_count;
  Marker text = base(samples.header.frame_id, samples.header.stamp, "sensor", 0, Marker::TEXT_VIEW_FACING);
  char line[64];
  std::snprintf(line, sizeof line, "F = %.2f N", force);
  text.text = line;
  text.pose.position.z = 0.07;  // above the 54 mm sensor cube however it lies (session_markers lifts it along world z)
  text.scale.z = 0.015;
  text.color = force >= threshold ? rgba(1.0f, 0.3f, 0.2f) : rgba(0.9f, 0.9f, 0.9f);
  a.markers.push_back(text);
  // A bar standing on the contact body (+z face), 10 mm per N.
  Marker bar = base(samples.header.frame_id, samples.header.stamp, "sensor", 1, Marker::CYLINDER);
  const double length = std::max(1e-4, 0.01 * force);
  bar.scale.x = bar.scale.y = 0.006;
  bar.scale.z = length;
  bar.pose.position.z = 0.0275 + 0.5 * length;
  bar.color = text.color;
  a.markers.push_back(bar);
  return a;
}

visualization_msgs::MarkerArray map_markers(const virtual_finishing::SurfaceMap& map) {
  visualization_msgs::MarkerArray a;
  const virtual_finishing::MapLayer* dra = nullptr;
  const virtual_finishing::MapLayer* area = nullptr;
  for (const auto& l : map.layers) {
    if (l.name == "dRa") dra = &l;
    if (l.name == "area") area = &l;
  }
  if (!dra || !area) return a;
  Marker m = base(map.header.frame_id, map.header.stamp, "dRa/" + map.header.frame_id + "/" + map.region, 0,
                  Marker::CUBE_LIST);
  m.pose = map.origin;
  m.scale.x = m.scale.y = 0.95 * map.cell_size;
  m.scale.z = 0.0002;
  m.frame_locked = true;
  for (std::uint32_t r = 0; r < map.rows; ++r)
    for (std::uint32_t c = 0; c < map.columns; ++c) {
      const std::size_t i = r * map.columns + c;
      if (area->values[i] <= 0.0) continue;
      geometry_msgs::Point p;
      p.x = (c + 0.5) * map.cell_size;
      p.y = (r + 0.5) * map.cell_size;
      p.z = 0.0003;  // just above the face
      m.points.push_back(p);
      // Cells no media reached stay grey, so the worked ones stand out.
      m.colors.push_back(dra->values[i] > 0.0 ? heat(dra->values[i] / 100.0) : rgba(0.45f, 0.45f, 0.45f, 0.6f));
    }
  a.markers.push_back(std::move(m));
  return a;
}

visualization_msgs::MarkerArray diagnosis_markers(const diagnose::LocatedRegions& d, const std::string& setting,
                                                  const std::string& workpiece_frame, const std::string& sensor_frame) {
  visualization_msgs::MarkerArray a;
  const double w = d.face_width;
  int id = 0;
  std::string force_text;
  for (const diagnose::LocatedRegion& g : d.regions) {
    if (g.setting != setting) continue;
    if (g.part == "force") {
      if (g.significant) {
        char line[160];
        std::snprintf(line, sizeof line, "%s: recorded %.3g, simulated %.3g (z %.1f -> %.1f)\n", g.observable.c_str(),
                      g.recorded, g.simulated, g.z, g.z_after);
        force_text += line;
      }
      continue;
    }
    // Body frame of the workpiece: the measured face at z = +w/2, x_w = x + w/2 (config/workpieces.yaml).
    Marker m = base(workpiece_frame, ros::Time(0), "diagnosis/face", id++, Marker::CUBE);
    // At least a fortieth of the face wide, ending at x_hi: an interval of one position (the
    // face's end, x_lo = x_hi) is a strip inside the face.
    const double hi = g.x_hi, lo = std::min(g.x_lo, hi - 0.025 * w);
    m.pose.position.x = 0.5 * (lo + hi) - 0.5 * w;
    m.pose.position.z = 0.5 * w + 0.0005;
    m.scale.x = 0.95 * (hi - lo);
    m.scale.y = w;
    m.scale.z = 0.0005;
    const float strength = static_cast<float>(std::min(1.0, std::abs(g.z) / 5.0));
    m.color = g.z > 0 ? rgba(1.0f, 1.0f - strength, 1.0f - strength, g.significant ? 0.95f : 0.35f)
                      : rgba(1.0f - strength, 1.0f - strength, 1.0f, g.significant ? 0.95f : 0.35f);
    m.frame_locked = true;
    a.markers.push_back(m);
  }
  Marker verdict = base(workpiece_frame, ros::Time(0), "diagnosis/verdict", 0, Marker::TEXT_VIEW_FACING);
  verdict.pose.position.z = 0.04;
  verdict.scale.z = 0.008;
  verdict.color = rgba(1.0f, 1.0f, 1.0f);
  verdict.text = setting + ": best explanation " + d.best;
  verdict.frame_locked = true;
  a.markers.push_back(verdict);
  if (!force_text.empty()) {
    Marker f = base(sensor_frame, ros::Time(0), "diagnosis/force", 0, Marker::TEXT_VIEW_FACING);
    f.pose.position.z = 0.07;
    f.scale.z = 0.006;
    f.color = rgba(1.0f, 0.8f, 0.3f);
    f.text = force_text;
    f.frame_locked = true;
    a.markers.push_back(f);
  }
  return a;
}

}  // namespace vf::nodes
