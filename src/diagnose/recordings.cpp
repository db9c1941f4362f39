#include "virtual_finishing/diagnose/recordings.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"
#include "virtual_finishing/diagnose/replay.hpp"
#include "virtual_finishing/sensor/sd_log.hpp"

namespace vf::diagnose {

using dem::ConfigError;

Recordings read_recordings(const std::string& index) {
  const dem::YamlReader root = dem::YamlReader::open(index);
  const dem::YamlReader r = root.child("recordings");
  r.only_keys({"process_length_min", "settings", "roughness_csv"});
  Recordings out;
  out.index = index;
  out.process_length_min = r.positive("process_length_min");
  out.roughness_csv = r.text("roughness_csv", "");
  const dem::YamlReader s = r.child("settings");
  if (!s.node().IsSequence() || s.size() == 0) r.fail("settings", "must be a non-empty list");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const dem::YamlReader e = s.item(i);
    e.only_keys({"name", "media", "disc_speed_rpm", "force_logs"});
    RecordedSetting rs{e.text("name"), e.text("media"), e.positive("disc_speed_rpm"), {}};
    const dem::YamlReader logs = e.child("force_logs");
    for (std::size_t k = 0; k < logs.size(); ++k) {
      const dem::YamlReader l = logs.item(k);
      l.only_keys({"file", "process_time_min"});
      rs.force_logs.push_back({l.text("file"), l.number("process_time_min")});
      if (rs.force_logs.back().process_time_min < 0) l.fail("process_time_min", "must be >= 0");
    }
    out.settings.push_back(rs);
  }
  return out;
}

void write_recordings(const Recordings& r) {
  std::ofstream out(r.index);
  if (!out) throw ConfigError(r.index + ": cannot be written");
  out << std::setprecision(12);
  out << "# Force-sensor SD-card logs and roughness readings of one study (docs/diagnosis.md).\n"
      << "recordings:\n  process_length_min: " << r.process_length_min << "   # min, process time before Ra was measured\n";
  if (!r.roughness_csv.empty()) out << "  roughness_csv: " << r.roughness_csv << "\n";
  out << "  settings:\n";
  for (const RecordedSetting& s : r.settings) {
    out << "    - name: \"" << s.name << "\"\n      media: \"" << s.media << "\"\n      disc_speed_rpm: " << s.disc_speed_rpm
        << "   # min^-1\n      force_logs:                 # process_time_min: start of the measurement (min)\n";
    for (const ForceLog& l : s.force_logs) out << "        - {file: " << l.file << ", process_time_min: " << l.process_time_min << "}\n";
  }
}

std::vector<RoughnessRow> read_roughness_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot be opened");
  std::string line;
  std::getline(in, line);
  if (line.rfind("setting,position_mm,ra_before_um,ra_after_um,repetition", 0) != 0)
    throw ConfigError(path + ":1: header must be 'setting,position_mm,ra_before_um,ra_after_um,repetition'");
  std::vector<RoughnessRow> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    const std::string where = path + ":" + std::to_string(number);
    if (f.size() != 5) throw ConfigError(where + ": 5 columns expected, found " + std::to_string(f.size()));
    RoughnessRow r;
    try {
      r = {f[0], std::stod(f[1]), std::stod(f[2]), std::stod(f[3]), std::stoi(f[4])};
    } catch (const std::logic_error&) {
      throw ConfigError(where + ": not a number in '" + line + "'");
    }
    if (!(r.ra_before_um > 0)) throw ConfigError(where + ": ra_before_um must be > 0");
    if (!(r.ra_after_um >= 0)) throw ConfigError(where + ": ra_after_um must be >= 0");
    rows.push_back(r);
  }
  return rows;
}

void write_roughness_csv(const std::string& path, const std::vector<RoughnessRow>& rows) {
  std::ofstream out(path);
  if (!out) throw ConfigError(path + ": cannot be written");
  out << "setting,position_mm,ra_before_um,ra_after_um,repetition\n" << std::setprecision(8);
  for (const RoughnessRow& r : rows)
    out << r.setting << ',' << r.position_mm << ',' << r.ra_before_um << ',' << r.ra_after_um << ',' << r.repetition << '\n';
}

std::vector<SettingData> load_recordings(const Recordings& r, const sensor::SensorConfig& sensor) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(r.index).parent_path();
  std::vector<SettingData> out;
  std::map<std::string, std::size_t> index;
  for (const RecordedSetting& s : r.settings) {
    SettingData d;
    d.setting = s.name;
    for (const ForceLog& l : s.force_logs) {
      const sensor::SdLog log = sensor::read_sd_log((dir / l.file).string());
      sensor::SensorConfig c = sensor;
      c.sample_rate_hz = log.header.sample_rate_hz;
      c.range_n = log.header.range_n;
      c.adc_bits = log.header.adc_bits;
      ForceWindow w{l.process_time_min / 60.0, log.counts.size() / log.header.sample_rate_hz, -1,
                    detect_events(log.counts, c, log.header.start_time)};
      d.windows.push_back(std::move(w));
    }
    index[s.name] = out.size();
    out.push_back(std::move(d));
  }
  if (r.roughness_csv.empty()) return out;
  const std::string csv = (dir / r.roughness_csv).string();
  std::map<std::string, std::map<int, std::map<double, double>>> dra;  // setting -> repetition -> x -> dRa
  for (const RoughnessRow& row : read_roughness_csv(csv)) {
    if (!index.count(row.setting)) throw ConfigError(csv + ": setting '" + row.setting + "' is not in " + r.index);
    dra[row.setting][row.repetition][row.position_mm * 1e-3] = 100.0 * (row.ra_before_um - row.ra_after_um) / row.ra_before_um;
  }
  for (const auto& [setting, reps] : dra) {
    Profile& p = out[index[setting]].profile;
    std::set<double> xs;
    for (const auto& [rep, values] : reps)
      for (const auto& [x, v] : values) xs.insert(x);
    p.x_w.assign(xs.begin(), xs.end());
    for (const auto& [rep, values] : reps) {
      if (values.size() != xs.size())
        throw ConfigError(csv + ": repetition " + std::to_string(rep) + " of '" + setting + "' lacks positions the others have");
      std::vector<double> row;
      for (double x : p.x_w) row.push_back(values.at(x));
      p.dra.push_back(row);
    }
  }
  return out;
}

std::vector<SettingPlan> plans_of(const Recordings& r) {
  std::vector<SettingPlan> plans;
  std::vector<SettingData> none;
  std::map<std::string, std::set<double>> positions;
  if (!r.roughness_csv.empty()) {
    const std::string csv = (std::filesystem::path(r.index).parent_path() / r.roughness_csv).string();
    for (const RoughnessRow& row : read_roughness_csv(csv)) positions[row.setting].insert(row.position_mm * 1e-3);
  }
  for (const RecordedSetting& s : r.settings) {
    SettingPlan p;
    p.name = s.name;
    for (const ForceLog& l : s.force_logs) p.process_times_h.push_back(l.process_time_min / 60.0);
    p.x_w.assign(positions[s.name].begin(), positions[s.name].end());
    p.process_length_h = r.process_length_min / 60.0;
    plans.push_back(p);
  }
  return plans;
}

}  // namespace vf::diagnose
