// The head of a machine experiment's config for the tests: every file from the source tree, the
// disc at the study's middle speed. A test appends its own machine keys (media, times, workpieces).
#pragma once

#include <string>

inline std::string machine_config_head() {
  const std::string root = VF_SOURCE_DIR;
  return "experiment: machine\n"
         "materials: " + root + "/config/materials.yaml\n"
         "dem: " + root + "/config/dem.yaml\n"
         "machine:\n"
         "  machine: " + root + "/config/machine.yaml\n"
         "  meshes_dir: " + root + "/meshes\n"
         "  media_file: " + root + "/config/media.yaml\n"
         "  workpieces_file: " + root + "/config/workpieces.yaml\n"
         "  disc_speed_rpm: 140\n";
}
