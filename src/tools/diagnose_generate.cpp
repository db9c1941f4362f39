// vf_diagnose_generate: recordings from a hidden truth (generator.hpp), for proving vf_diagnose.
//   vf_diagnose_generate --out DIR [--truth MECHANISM=VALUE ...] [--settings "MEDIA:RPM,..."]
//                        [--config FILE] [--seed N] [--set key=value ...]
// Writes DIR/recordings/ (what the tool gets) and DIR/truth.yaml (what it must not see).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "diagnose_common.hpp"
#include "virtual_finishing/diagnose/generator.hpp"

int main(int argc, char** argv) {
  std::string out, config = VF_CONFIG_DIR "/diagnose.yaml", settings_arg = "RS 11 G:120,RS 11 G:140,RS 11 G:160";
  std::uint64_t seed = 1;
  std::vector<std::string> overrides;
  vf::diagnose::TruthSpec truth;
  const char* usage =
      "usage: vf_diagnose_generate --out DIR [--truth MECHANISM=VALUE ...] [--settings \"MEDIA:RPM,...\"] "
      "[--config FILE] [--seed N] [--set key=value ...]\n";
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--out" && i + 1 < argc) out = argv[++i];
      else if (a == "--config" && i + 1 < argc) config = argv[++i];
      else if (a == "--settings" && i + 1 < argc) settings_arg = argv[++i];
      else if (a == "--seed" && i + 1 < argc) seed = std::stoull(argv[++i]);
      else if (a == "--set" && i + 1 < argc) overrides.push_back(argv[++i]);
      else if (a == "--truth" && i + 1 < argc) {
        const std::string t = argv[++i];
        const auto eq = t.find('=');
        if (eq == std::string::npos) throw std::invalid_argument("--truth " + t + ": expected MECHANISM=VALUE");
        truth.mechanisms.push_back({t.substr(0, eq), std::stod(t.substr(eq + 1))});
      } else {
        std::cerr << usage;
        return 2;
      }
    }
    if (out.empty()) {
      std::cerr << usage;
      return 2;
    }
    namespace d = vf::diagnose;
    const d::DiagnoseConfig c = d::load_diagnose_config(config, overrides);
    for (const auto& [name, value] : truth.mechanisms) {
      const d::Mechanism& m = d::find_mechanism(c.mechanisms, name);
      const auto& q = m.parameters.front();
      if (!(value >= q.lo && value <= q.hi))
        throw std::invalid_argument("--truth " + name + "=" + std::to_string(value) + ": outside the library's range of " + q.name);
    }
    std::vector<d::RecordedSetting> settings;
    std::stringstream list(settings_arg);
    for (std::string item; std::getline(list, item, ',');) {
      const auto colon = item.rfind(':');
      if (colon == std::string::npos) throw std::invalid_argument("--settings " + item + ": expected MEDIA:RPM");
      const double rpm = std::stod(item.substr(colon + 1));
      std::ostringstream name;
      name << item.substr(0, colon) << ' ' << rpm;
      settings.push_back({name.str(), item.substr(0, colon), rpm, {}});
    }
    if (settings.empty()) throw std::invalid_argument("--settings: no setting");
    const auto sensor = vf::sensor::load_sensor_config(c.sensor_config);
    const auto predictor = vf::predict::load_predictor_config(c.predictor_config);
    // A truth that changes the bulk flow is a machine of its own: its DEM runs have the mechanism in
    // them, and the baseline's machine at the same seeds gives the headline figures to conceal against.
    std::vector<std::string> flow;
    for (const auto& [name, value] : truth.mechanisms) {
      const d::Mechanism& m = d::find_mechanism(c.mechanisms, name);
      if (m.acts_in != d::ActsIn::Flow || value == 0) continue;
      if (!flow.empty()) throw std::invalid_argument("--truth: at most one mechanism of the bulk flow at a time");
      flow = d::flow_overrides(m, value, c.fluid_density);
    }
    auto truth_model = [&](const std::vector<std::string>& overrides) {
      auto runs = vf::tools::runs_of(c, settings, c.generator.population_seed, c.generator.population_runs, overrides);
      for (auto& setting : runs) setting = {d::merge_runs(setting)};
      const double face = runs.front().front().face_width;
      return std::make_unique<d::ForwardModel>(std::move(runs), d::generator_plans(settings, c, sensor, face), sensor, predictor,
                                               c.forward);
    };
    const auto model = truth_model(flow);
    const auto baseline_machine = flow.empty() ? nullptr : truth_model({});
    const d::GeneratedTruth g = d::generate_recordings(*model, c, settings, truth, sensor,
                                                       (std::filesystem::path(out) / "recordings").string(), seed,
                                                       baseline_machine.get());
    std::ofstream t(std::filesystem::path(out) / "truth.yaml");
    t.precision(10);
    t << "# The hidden truth of " << out << "/recordings (not for the tool).\ntruth:\n  mechanisms:";
    if (truth.mechanisms.empty()) t << " []";
    t << '\n';
    for (const auto& [name, value] : truth.mechanisms) t << "    - {name: " << name << ", value: " << value << "}\n";
    t << "  stiffness_scale: " << g.params.stiffness_scale << "      # -, concealment\n"
      << "  coefficient_scale: " << g.params.coefficient_scale << "    # -, concealment\n"
      << "  headline_force_N: [" << g.headline_force_baseline << ", " << g.headline_force << "]   # baseline, concealed\n"
      << "  headline_dra_percent: [" << g.headline_dra_baseline << ", " << g.headline_dra << "]\n"
      << "  concealed: " << (g.concealed ? "true" : "false") << "   # headlines matched (else f_k or the coefficient hit its range)\n"
      << "  signal_chi2: " << g.signal_chi2 << "   # the effect's chi^2 at best (no simulation noise, f_k and coefficient refitted; generator.hpp)\n"
      << "  tool_signal_chi2: " << g.tool_signal_chi2
      << "   # the same through the tool's uncertainty, with the simulation's variance of its DEM stage (generator.hpp)\n";
    if (!g.concealed)
      std::cerr << "vf_diagnose_generate: the headline figures could not be matched within the ordinary parameters' "
                   "ranges; the effect is not concealed (truth.yaml says so)\n";
    std::cout << "recordings: " << out << "/recordings/recordings.yaml; truth: " << out << "/truth.yaml\n";
  } catch (const std::exception& e) {
    std::cerr << "vf_diagnose_generate: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
