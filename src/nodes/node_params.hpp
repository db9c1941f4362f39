// Reading a node's private parameters (loaded from config/ros/*.yaml by the launch files):
// a missing or out-of-range value stops the node with a message that names the parameter.
#pragma once

#include <string>
#include <vector>

#include <ros/ros.h>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"
#include "virtual_finishing/sensor/sensor_config.hpp"

namespace vf::nodes {

inline std::string param_text(const ros::NodeHandle& nh, const std::string& key) {
  std::string v;
  if (!nh.getParam(key, v) || v.empty())
    throw dem::ConfigError(nh.resolveName(key) + ": missing (set it in the launch file or config/ros/)");
  return v;
}

inline std::string param_text(const ros::NodeHandle& nh, const std::string& key, const std::string& fallback) {
  std::string v;
  return nh.getParam(key, v) ? v : fallback;
}

inline double param_positive(const ros::NodeHandle& nh, const std::string& key, double fallback) {
  double v = fallback;
  nh.getParam(key, v);
  if (!(v > 0.0)) throw dem::ConfigError(nh.resolveName(key) + " = " + std::to_string(v) + ": must be > 0");
  return v;
}

// A list of "key.path=value" overrides (see YamlReader::open); empty when not set.
inline std::vector<std::string> param_overrides(const ros::NodeHandle& nh, const std::string& key) {
  std::vector<std::string> v;
  if (nh.hasParam(key) && !nh.getParam(key, v))
    throw dem::ConfigError(nh.resolveName(key) + ": must be a list of \"key.path=value\" strings");
  return v;
}

// The sensor model of `file` with overrides ("sensor.threshold_n=0.5").
inline sensor::SensorConfig sensor_config(const std::string& file, const std::vector<std::string>& overrides) {
  return sensor::parse_sensor_config(dem::YamlReader::open(file, overrides).child("sensor"));
}

inline bool param_flag(const ros::NodeHandle& nh, const std::string& key, bool fallback) {
  bool v = fallback;
  nh.getParam(key, v);
  return v;
}

}  // namespace vf::nodes
