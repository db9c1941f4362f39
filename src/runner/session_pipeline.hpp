// The whole session in one process (offline runner): the simulator's messages go to the bag
// and, exactly as the live nodes would receive them, through the force sensor and the
// roughness predictor, whose messages go to the bag too.
#pragma once

#include <memory>
#include <type_traits>

#include <rosbag/bag.h>

#include "../nodes/outlets.hpp"
#include "../nodes/predictor_pipeline.hpp"
#include "../nodes/sensor_pipeline.hpp"
#include "../nodes/sim_recorder.hpp"

namespace vf::runner {

class SessionOut {
 public:
  SessionOut(rosbag::Bag* bag, nodes::SensorPipeline& sensor, nodes::PredictorPipeline& predictor)
      : sensor_(sensor), predictor_(predictor) {
    if (bag) bag_ = std::make_unique<nodes::BagOut>(*bag);
  }

  template <class M>
  void put(const std::string& topic, const M& msg, const ros::Time& stamp, bool latched) {
    if (bag_) bag_->put(topic, msg, stamp, latched);
    if constexpr (std::is_same_v<M, virtual_finishing::SurfaceLoad>) sensor_.on_load(msg, *this);
    if constexpr (std::is_same_v<M, virtual_finishing::SceneLayout>) predictor_.on_layout(msg);
    if constexpr (std::is_same_v<M, virtual_finishing::ContactEvents>) predictor_.on_contacts(msg, *this);
  }
  long messages() const { return bag_ ? bag_->messages() : 0; }

 private:
  std::unique_ptr<nodes::BagOut> bag_;
  nodes::SensorPipeline& sensor_;
  nodes::PredictorPipeline& predictor_;
};

}  // namespace vf::runner
