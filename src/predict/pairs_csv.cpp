// CSV of (I_c, dRa) pairs (pairs_csv.hpp).
#include "virtual_finishing/predict/pairs_csv.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"

namespace vf::predict {

using vf::dem::ConfigError;

namespace {

constexpr const char* kIntensity = "intensity_W_m2";
constexpr const char* kDra = "dRa_percent";

std::string trim(const std::string& s) {
  const char* space = " \t\r\n\"'";
  const std::size_t a = s.find_first_not_of(space);
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(space) - a + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) fields.push_back(trim(f));
  if (!line.empty() && line.back() == ',') fields.push_back("");
  return fields;
}

}  // namespace

PairsTable read_pairs_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the pairs CSV");
  PairsTable table;
  std::string line;
  int number = 0, col_i = -1, col_d = -1;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> fields = split(line);
    const std::string where = path + ":" + std::to_string(number);
    if (!header) {
      header = true;
      for (std::size_t k = 0; k < fields.size(); ++k) {
        if (fields[k] == kIntensity) col_i = static_cast<int>(k);
        if (fields[k] == kDra) col_d = static_cast<int>(k);
      }
      if (col_i < 0 || col_d < 0)
        throw ConfigError(where + ": the header '" + t + "' lacks the column " + (col_i < 0 ? kIntensity : kDra) +
                          " (needed: " + kIntensity + ", " + kDra + ")");
      continue;
    }
    double v[2];
    const int cols[2] = {col_i, col_d};
    const char* names[2] = {kIntensity, kDra};
    for (int k = 0; k < 2; ++k) {
      if (cols[k] >= static_cast<int>(fields.size()) || fields[cols[k]].empty())
        throw ConfigError(where + ": no value in column " + names[k]);
      const std::string& f = fields[cols[k]];
      char* end = nullptr;
      v[k] = std::strtod(f.c_str(), &end);
      if (end == f.c_str() || *end != '\0' || !std::isfinite(v[k]))
        throw ConfigError(where + ": " + names[k] + " = '" + f + "' is not a number");
    }
    if (!(v[0] > 0.0)) throw ConfigError(where + ": " + kIntensity + " = " + fields[col_i] + ": must be > 0 W/m^2");
    if (!(v[1] > 0.0) || v[1] > 100.0)
      throw ConfigError(where + ": " + kDra + " = " + fields[col_d] + ": must be in (0, 100] %");
    table.pairs.emplace_back(v[0], v[1]);
    table.lines.push_back(number);
  }
  if (!header) throw ConfigError(path + ": empty, no header with " + kIntensity + ", " + kDra);
  return table;
}

}  // namespace vf::predict
