// vf_import_sensor_log: turns a force sensor SD-card log (real or emulated, format in
// docs/sensor_log_format.md) into a bag with the sensor topics of a live session: /clock,
// /sensor/samples, /sensor/contacts, /sensor/summary, analysed by the same chain.
//   vf_import_sensor_log LOG [--out BAG] [--sensor FILE] [--sensor-set KEY=VALUE ...] [--batch S]
#include <filesystem>
#include <iostream>

#include <rosbag/bag.h>
#include <rosgraph_msgs/Clock.h>

#include "../nodes/node_params.hpp"
#include "../nodes/outlets.hpp"
#include "../nodes/sensor_pipeline.hpp"
#include "virtual_finishing/dem/config_error.hpp"

int main(int argc, char** argv) {
  std::string input, out, sensor_file = VF_CONFIG_DIR "/sensor.yaml";
  double batch = 0.01;
  std::vector<std::string> overrides;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--sensor" && i + 1 < argc) sensor_file = argv[++i];
    else if (a == "--batch" && i + 1 < argc) batch = std::stod(argv[++i]);
    else if (a == "--sensor-set" && i + 1 < argc) overrides.push_back(argv[++i]);
    else if (input.empty() && a[0] != '-') input = a;
    else {
      std::cerr << "usage: vf_import_sensor_log LOG [--out BAG] [--sensor FILE] [--sensor-set KEY=VALUE ...] [--batch S]\n"
                   "  --sensor: threshold, measurement duration and repetitions (config/sensor.yaml); the\n"
                   "  sample rate, range and ADC bits come from the log's header\n";
      return 2;
    }
  }
  if (input.empty()) return 2;
  if (out.empty()) out = std::filesystem::path(input).replace_extension(".bag").string();
  try {
    const vf::sensor::SdLog log = vf::sensor::read_sd_log(input);
    vf::sensor::SensorConfig config = vf::nodes::sensor_config(sensor_file, overrides);
    // The device's own figures win over the config's.
    config.sample_rate_hz = log.header.sample_rate_hz;
    config.range_n = log.header.range_n;
    config.adc_bits = log.header.adc_bits;
    vf::nodes::SensorPipeline chain(config, "");
    rosbag::Bag bag;
    bag.open(out, rosbag::bagmode::Write);
    bag.setCompression(rosbag::compression::LZ4);
    vf::nodes::BagOut outlet(bag);
    const std::size_t per_batch = std::max<std::size_t>(1, static_cast<std::size_t>(batch * config.sample_rate_hz));
    for (std::size_t i = 0; i < log.counts.size(); i += per_batch) {
      const std::size_t n = std::min(per_batch, log.counts.size() - i);
      const double t0 = log.header.start_time + static_cast<double>(i) / config.sample_rate_hz;
      rosgraph_msgs::Clock clock;
      clock.clock = vf::nodes::sim_stamp(t0);
      outlet.put("/clock", clock, clock.clock, false);
      chain.on_counts(t0, std::vector<std::uint16_t>(log.counts.begin() + i, log.counts.begin() + i + n), outlet);
    }
    chain.finish(outlet);
    bag.close();
    std::cout << input << ": " << log.counts.size() << " samples, " << chain.summaries().size()
              << " complete measurements -> " << out << '\n';
    for (const vf::sensor::MeasurementSummary& s : chain.summaries())
      std::cout << "  measurement " << s.measurement << ": " << s.contacts << " contacts, mean force " << s.mean_force
                << " N, " << s.contact_frequency << " Hz\n";
    return 0;
  } catch (const vf::dem::ConfigError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
