// The roughness predictor's chain (SPEC 9): contact work on grids over the workpieces' planar
// regions, I_c and dRa per cell, the x_w profile of the measured face. The roughness_predictor
// node feeds it from /dem/layout and /dem/contacts, the offline runner and vf_predict_bag with
// the same messages, so all give the same maps.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "conversions.hpp"
#include "virtual_finishing/dem/mesh.hpp"
#include "virtual_finishing/predict/predictor_config.hpp"
#include "virtual_finishing/predict/profile.hpp"
#include "virtual_finishing/predict/roughness_model.hpp"

namespace vf::nodes {

class PredictorPipeline {
 public:
  // Publishes the maps every `publish_period` s of simulated time; writes profile CSVs into
  // `output_dir` (none if empty).
  PredictorPipeline(const predict::PredictorConfig& c, std::string output_dir, double publish_period)
      : config_(c), model_(c), dir_(std::move(output_dir)), period_(publish_period) {}

  // Pieces that appear get a map per configured region their mesh has.
  void on_layout(const virtual_finishing::SceneLayout& m) {
    for (std::size_t k = 0; k < m.piece_frames.size(); ++k) {
      const std::string& frame = m.piece_frames[k];
      if (pieces_.count(frame)) continue;
      Piece& p = pieces_[frame];
      p.start = sim_seconds(m.header.stamp);
      const dem::TriangleMesh mesh = dem::load_stl(m.piece_meshes[k], {});
      for (const std::string& region : config_.regions) {
        bool has = false;
        for (const std::string& n : mesh.region_names) has = has || n == region;
        if (has) p.maps.emplace_back(predict::SurfaceGrid::from_region(mesh, region, config_.cell_size, config_.planarity_tolerance_deg), config_);
      }
      for (const virtual_finishing::ContactEvent& e : early_[frame])
        for (predict::IntensityMap& map : p.maps) map.add(from_msg(e));
      early_.erase(frame);
    }
  }

  template <class Out>
  void on_contacts(const virtual_finishing::ContactEvents& m, Out& out) {
    for (const virtual_finishing::ContactEvent& e : m.events) {
      auto it = pieces_.find(e.body_frame);
      if (it == pieces_.end()) {
        // Live, a contact may overtake the layout that introduces its piece (separate topics).
        early_[e.body_frame].push_back(e);
        continue;
      }
      for (predict::IntensityMap& map : it->second.maps) map.add(from_msg(e));
    }
    now_ = sim_seconds(m.header.stamp);
    if (next_publish_ < 0.0) next_publish_ = now_ + period_;
    if (now_ + 1e-9 >= next_publish_) {
      publish(out);
      next_publish_ += period_;
    }
  }

  template <class Out>
  void publish(Out& out) {
    for (auto& [frame, p] : pieces_) {
      const double interval = now_ - p.start;
      if (interval <= 0.0) continue;
      for (const predict::IntensityMap& map : p.maps) {
        out.put("/predictor/maps", to_msg(map, frame, interval, now_), sim_stamp(now_), false);
        if (!dir_.empty() && map.grid().region() == config_.profile_region)
          predict::write_profile_csv(profile_file(frame), predict::x_w_profile(map, model_, interval));
      }
    }
  }

  std::string profile_file(const std::string& frame) const { return dir_ + "/profile_" + frame + ".csv"; }
  std::vector<std::string> profile_files() const {
    std::vector<std::string> files;
    for (const auto& [frame, p] : pieces_)
      for (const predict::IntensityMap& map : p.maps)
        if (!dir_.empty() && map.grid().region() == config_.profile_region) files.push_back(profile_file(frame));
    return files;
  }

 private:
  struct Piece {
    double start = 0.0;   // s, when the piece joined: dt_c counts from here
    std::vector<predict::IntensityMap> maps;
  };
  predict::PredictorConfig config_;
  predict::RoughnessModel model_;
  std::string dir_;
  double period_;
  double now_ = 0.0, next_publish_ = -1.0;
  std::map<std::string, Piece> pieces_;
  std::map<std::string, std::vector<virtual_finishing::ContactEvent>> early_;
};

}  // namespace vf::nodes
