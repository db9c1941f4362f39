// Where messages go: published live (LiveOut) or written to a bag (BagOut). Both take
// put(topic, message, stamp, latched), the interface SimRecorder and the pipelines write to.
#pragma once

#include <map>
#include <string>

#include <ros/ros.h>
#include <rosbag/bag.h>

namespace vf::nodes {

class LiveOut {
 public:
  explicit LiveOut(ros::NodeHandle nh, int queue = 1000) : nh_(nh), queue_(queue) {}
  // Advertise before the run so that subscribers are connected when the first message goes out.
  template <class M>
  void advertise(const std::string& topic, bool latched = false) {
    pubs_[topic] = nh_.advertise<M>(topic, queue_, latched);
  }
  template <class M>
  void put(const std::string& topic, const M& msg, const ros::Time& /*stamp*/, bool latched) {
    auto it = pubs_.find(topic);
    if (it == pubs_.end()) it = pubs_.emplace(topic, nh_.advertise<M>(topic, queue_, latched)).first;
    it->second.publish(msg);
  }
  int subscribers(const std::string& topic) const {
    auto it = pubs_.find(topic);
    return it == pubs_.end() ? 0 : static_cast<int>(it->second.getNumSubscribers());
  }

 private:
  ros::NodeHandle nh_;
  int queue_;
  std::map<std::string, ros::Publisher> pubs_;
};

class BagOut {
 public:
  explicit BagOut(rosbag::Bag& bag) : bag_(bag) {}
  template <class M>
  void put(const std::string& topic, const M& msg, const ros::Time& stamp, bool /*latched*/) {
    bag_.write(topic, stamp, msg);
    ++messages_;
  }
  long messages() const { return messages_; }

 private:
  rosbag::Bag& bag_;
  long messages_ = 0;
};

}  // namespace vf::nodes
