// Writes the media state of a running simulation to a rosbag (lz4-compressed).
#pragma once

#include <rosbag/bag.h>

#include <string>

#include "virtual_finishing/experiments/experiment.hpp"

namespace vf::runner {

// Topics: /clock (rosgraph_msgs/Clock) and /media/poses (geometry_msgs/PoseArray, frame "world",
// positions in m, orientations of the bodies), one message per frame, stamped with simulated time.
class BagWriter : public experiments::FrameSink {
 public:
  explicit BagWriter(const std::string& path);
  ~BagWriter() override;
  void write(const dem::Simulation& sim) override;
  void close();
  int frames() const { return frames_; }

 private:
  rosbag::Bag bag_;
  bool open_ = false;
  int frames_ = 0;
};

}  // namespace vf::runner
