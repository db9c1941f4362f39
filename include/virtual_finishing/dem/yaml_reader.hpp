// Reading typed, range-checked values from YAML with errors that name the file and key.
#pragma once

#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

#include "virtual_finishing/dem/types.hpp"

namespace vf::dem {

// A YAML map together with where it came from ("file.yaml: key.path"), so every error can
// name the file and the full key.
class YamlReader {
 public:
  YamlReader(YAML::Node node, std::string file, std::string path = "")
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}
  // Opens a file; throws ConfigError when it cannot be read or parsed.
  static YamlReader open(const std::string& file);
  // The same with values replaced: each override is "dotted.key=value" (value in YAML), e.g.
  // "machine.disc_speed_rpm=160"; the key's parent maps must exist. A map given for a key that
  // holds a map sets the keys it names and keeps the others; a list or a scalar replaces.
  // Errors name the override.
  static YamlReader open(const std::string& file, const std::vector<std::string>& overrides);

  bool has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }
  YamlReader child(const std::string& key) const;   // required map or sequence
  YamlReader item(std::size_t i) const;             // i-th element of a sequence
  std::size_t size() const { return node_.size(); }
  const YAML::Node& node() const { return node_; }
  const std::string& file() const { return file_; }
  std::string where(const std::string& key) const;  // "file: path.key"

  double number(const std::string& key) const;                     // required
  double number(const std::string& key, double fallback) const;    // optional
  std::string text(const std::string& key) const;                  // a key without a value: ""
  std::string text(const std::string& key, const std::string& fallback) const;
  Vec3 vec3(const std::string& key) const;
  // A required list of `min_count` .. `max_count` finite numbers; `what` says what the list is
  // ("a range [lo, hi]") in the message of a bad one.
  std::vector<double> numbers(const std::string& key, std::size_t min_count, std::size_t max_count,
                              const std::string& what) const;
  Vec3 vec3(const std::string& key, const Vec3& fallback) const;
  bool flag(const std::string& key, bool fallback) const;

  // Range checks that throw ConfigError("file: key = value: must be ...").
  double positive(const std::string& key) const;
  double positive(const std::string& key, double fallback) const;
  double in_range(const std::string& key, double lo, double hi, double fallback) const;
  // A whole number in [lo, hi] (a fraction is refused, not cut), required or with a fallback.
  int whole(const std::string& key, int lo, int hi) const;
  int whole(const std::string& key, int lo, int hi, int fallback) const;
  // Refuses keys that are not in the given list (catches typos).
  void only_keys(std::initializer_list<const char*> allowed) const;

  [[noreturn]] void fail(const std::string& key, const std::string& why) const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

// Resolves `relative` against the folder of `file` (absolute paths are returned as they are).
std::string resolve_path(const std::string& file, const std::string& relative);

}  // namespace vf::dem
