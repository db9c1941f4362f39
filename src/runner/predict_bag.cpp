// vf_predict_bag: runs the roughness predictor on a recorded session bag (its /dem/layout and
// /dem/contacts, in recorded order), writes the maps to DIR/predicted.bag and the x_w profiles
// as CSV, and with --compare checks every map against the /predictor/maps the session recorded.
//   vf_predict_bag SESSION.bag [--out DIR] [--predictor FILE] [--session FILE] [--compare]
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <tuple>

#include <rosbag/view.h>

#include "../nodes/outlets.hpp"
#include "../nodes/predictor_pipeline.hpp"
#include "session_params.hpp"
#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"

namespace {

using virtual_finishing::SurfaceMap;
using MapKey = std::tuple<std::string, std::string, ros::Time>;

MapKey key_of(const SurfaceMap& m) { return {m.header.frame_id, m.region, m.header.stamp}; }

// Writes the maps to the output bag and keeps them for the comparison.
class MapsOut {
 public:
  explicit MapsOut(rosbag::Bag& bag) : bag_(bag) {}
  template <class M>
  void put(const std::string& topic, const M& msg, const ros::Time& stamp, bool latched) {
    bag_.put(topic, msg, stamp, latched);
    if constexpr (std::is_same_v<M, SurfaceMap>) maps[key_of(msg)] = msg;
  }
  std::map<MapKey, SurfaceMap> maps;

 private:
  vf::nodes::BagOut bag_;
};

// Largest difference between two maps' layers, relative to the larger magnitude of each layer.
double difference(const SurfaceMap& a, const SurfaceMap& b) {
  if (a.layers.size() != b.layers.size() || a.rows != b.rows || a.columns != b.columns) return INFINITY;
  double worst = std::abs(a.interval - b.interval) / std::max(1e-300, std::abs(a.interval));
  for (std::size_t l = 0; l < a.layers.size(); ++l) {
    double scale = 1e-300, diff = 0.0;
    for (std::size_t i = 0; i < a.layers[l].values.size(); ++i) {
      scale = std::max(scale, std::abs(a.layers[l].values[i]));
      diff = std::max(diff, std::abs(a.layers[l].values[i] - b.layers[l].values[i]));
    }
    worst = std::max(worst, diff / scale);
  }
  return worst;
}

int usage() {
  std::cerr << "usage: vf_predict_bag SESSION.bag [--out DIR] [--predictor FILE] [--session FILE] [--compare]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string input, out;
  std::string predictor_file = VF_CONFIG_DIR "/predictor.yaml", session = VF_CONFIG_DIR "/session.yaml";
  bool compare = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--predictor" && i + 1 < argc) predictor_file = argv[++i];
    else if (a == "--session" && i + 1 < argc) session = argv[++i];
    else if (a == "--compare") compare = true;
    else if (input.empty() && a[0] != '-') input = a;
    else return usage();
  }
  if (input.empty()) return usage();
  if (out.empty()) out = std::filesystem::path(input).parent_path().string() + "/predicted";
  try {
    const vf::predict::PredictorConfig config = vf::predict::load_predictor_config(predictor_file);
    const double period = vf::runner::read_publish_period(session);
    std::filesystem::create_directories(out);
    rosbag::Bag in;
    try {
      in.open(input, rosbag::bagmode::Read);
    } catch (const rosbag::BagException& e) {
      throw vf::dem::ConfigError(input + ": not a readable bag (" + e.what() + ")");
    }
    rosbag::Bag result;
    result.open(out + "/predicted.bag", rosbag::bagmode::Write);
    MapsOut maps(result);
    vf::nodes::PredictorPipeline pipeline(config, out, period);
    std::map<MapKey, SurfaceMap> recorded;
    long contacts = 0;
    for (const rosbag::MessageInstance& m : rosbag::View(in, rosbag::TopicQuery({"/dem/layout", "/dem/contacts", "/predictor/maps"}))) {
      if (auto l = m.instantiate<virtual_finishing::SceneLayout>()) pipeline.on_layout(*l);
      if (auto c = m.instantiate<virtual_finishing::ContactEvents>()) {
        contacts += static_cast<long>(c->events.size());
        pipeline.on_contacts(*c, maps);
      }
      if (auto s = m.instantiate<SurfaceMap>()) recorded[key_of(*s)] = *s;
    }
    pipeline.publish(maps);
    result.close();
    std::cout << input << ": " << contacts << " contacts, " << maps.maps.size() << " maps -> " << out
              << "/predicted.bag\n";
    for (const std::string& f : pipeline.profile_files()) std::cout << "profile: " << f << '\n';
    if (!compare) return 0;
    if (recorded.empty()) {
      std::cerr << "compare: " << input << " holds no /predictor/maps\n";
      return 4;
    }
    double worst = 0.0;
    for (const auto& [key, live] : recorded) {
      auto it = maps.maps.find(key);
      if (it == maps.maps.end()) {
        std::cerr << "compare: no map for " << std::get<0>(key) << "/" << std::get<1>(key) << " at t = "
                  << std::get<2>(key).toSec() << " s\n";
        return 4;
      }
      worst = std::max(worst, difference(live, it->second));
    }
    std::cout << "compare: " << recorded.size() << " recorded maps, largest relative difference " << worst << '\n';
    return worst <= 1e-9 ? 0 : 4;
  } catch (const vf::dem::ConfigError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
