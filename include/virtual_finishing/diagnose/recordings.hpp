// Real recordings as the diagnosis reads them: an index (recordings.yaml) naming the settings,
// each setting's force-sensor SD-card logs (one per 30 s measurement, with its time in the
// process) and a roughness CSV. docs/diagnosis.md documents the formats.
//
// Roughness CSV: header `setting,position_mm,ra_before_um,ra_after_um,repetition`, one row per
// reading; position_mm is x_w (0 .. 20 mm across the measured face), repetition a whole number
// (one workpiece). dRa = (Ra before - Ra after) / Ra before.
#pragma once

#include <string>
#include <vector>

#include "virtual_finishing/diagnose/forward_model.hpp"
#include "virtual_finishing/diagnose/observables.hpp"
#include "virtual_finishing/sensor/sensor_config.hpp"

namespace vf::diagnose {

struct ForceLog {
  std::string file;                // SD-card log, relative to the index
  double process_time_min = 0;     // min, when in the process the measurement started
};

struct RecordedSetting {
  std::string name;                // e.g. "RS 11 G 140"
  std::string media;               // media type (config/media.yaml)
  double disc_speed_rpm = 0;       // min^-1
  std::vector<ForceLog> force_logs;
};

struct Recordings {
  std::string index;               // path of recordings.yaml
  double process_length_min = 0;   // min, process time before the roughness was measured
  std::vector<RecordedSetting> settings;
  std::string roughness_csv;       // relative to the index ("" = none)
};

struct RoughnessRow {
  std::string setting;
  double position_mm = 0, ra_before_um = 0, ra_after_um = 0;
  int repetition = 0;
};

// Throws ConfigError naming the file and key (or line) for anything malformed.
Recordings read_recordings(const std::string& index);
void write_recordings(const Recordings& r);
std::vector<RoughnessRow> read_roughness_csv(const std::string& path);
void write_roughness_csv(const std::string& path, const std::vector<RoughnessRow>& rows);

// The data of every setting: each log through the contact detection of `sensor` (as an imported
// SD-card log), the roughness rows as dRa profiles.
std::vector<SettingData> load_recordings(const Recordings& r, const sensor::SensorConfig& sensor);

// What the simulation has to produce to match: the measurements' process times, the positions.
std::vector<SettingPlan> plans_of(const Recordings& r);

}  // namespace vf::diagnose
