// Reading measured (I_c, dRa) pairs from a CSV for refitting the power law.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace vf::predict {

struct PairsTable {
  std::vector<std::pair<double, double>> pairs;  // (I_c in W/m^2, dRa in %)
  std::vector<int> lines;                        // the line of each pair in the file (1-based)
};

// The first line that is not empty and not a '#' comment is the header; it must name the
// columns intensity_W_m2 and dRa_percent (any order, other columns ignored, surrounding spaces
// and quotes dropped). Empty and '#' lines are skipped. Throws vf::dem::ConfigError naming the
// file (and the line) for a file that cannot be read, a missing column, a missing field, a bad
// number, an intensity <= 0 or a dRa outside (0, 100] %.
PairsTable read_pairs_csv(const std::string& path);

}  // namespace vf::predict
