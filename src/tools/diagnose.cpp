// vf_diagnose: where, why and what to change when recordings disagree with the simulation.
//   vf_diagnose RECORDINGS.yaml [--config FILE] [--out DIR] [--seed N] [--compare-only] [--set key=value ...]
// Runs the baseline's DEM once per recorded setting (cached), compares, locates, ranks the
// mechanism library, fits the winner and writes DIR/report.json and DIR/report.md
// (scripts/plot_diagnosis.py draws them) and DIR/regions.yaml (the diagnosis_markers node shows it).
// --compare-only stops after compare and locate (seconds instead of minutes: no candidate is fitted).
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "diagnose_common.hpp"
#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/diagnose/diagnosis.hpp"
#include "virtual_finishing/diagnose/located_regions.hpp"

int main(int argc, char** argv) {
  std::string recordings, out, config = VF_CONFIG_DIR "/diagnose.yaml";
  std::uint64_t seed = 1;
  std::vector<std::string> overrides;
  bool explain = true;
  const char* usage = "usage: vf_diagnose RECORDINGS.yaml [--config FILE] [--out DIR] [--seed N] [--compare-only] [--set key=value ...]\n";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) config = argv[++i];
    else if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--seed" && i + 1 < argc) {
      const char* text = argv[++i];
      char* end = nullptr;
      seed = std::strtoull(text, &end, 10);
      if (*text == '\0' || *end != '\0') {
        std::cerr << "vf_diagnose: --seed " << text << ": not a whole number\n";
        return 2;
      }
    }
    else if (a == "--compare-only") explain = false;
    else if (a == "--set" && i + 1 < argc) overrides.push_back(argv[++i]);
    else if (recordings.empty() && a[0] != '-') recordings = a;
    else {
      std::cerr << usage;
      return 2;
    }
  }
  if (recordings.empty()) {
    std::cerr << usage;
    return 2;
  }
  if (out.empty()) out = (std::filesystem::path(recordings).parent_path() / "diagnosis").string();
  try {
    namespace d = vf::diagnose;
    const d::DiagnoseConfig c = d::load_diagnose_config(config, overrides);
    const auto sensor = vf::sensor::load_sensor_config(c.sensor_config);
    const auto predictor = vf::predict::load_predictor_config(c.predictor_config);
    const d::Recordings rec = d::read_recordings(recordings);
    const auto real = d::load_recordings(rec, sensor);
    d::ForwardModel model(vf::tools::runs_of(c, rec.settings, c.population_seed, c.population_runs), d::plans_of(rec), sensor, predictor,
                          c.forward);
    // The flow candidates' machines: the same settings and seeds with the mechanism in the DEM; and
    // the baseline's on the next sets of seeds, against which they must win.
    d::FlowModels flow(
        model,
        [&](const d::Mechanism& m, double value) {
          return std::make_unique<d::ForwardModel>(
              vf::tools::runs_of(c, rec.settings, c.population_seed, c.population_runs, d::flow_overrides(m, value, c.fluid_density)),
              d::plans_of(rec), sensor, predictor, c.forward);
        },
        [&](int k) {
          return std::make_unique<d::ForwardModel>(
              vf::tools::runs_of(c, rec.settings, c.population_seed + k * c.population_runs, c.population_runs),
              d::plans_of(rec), sensor, predictor, c.forward);
        },
        c.flow_values);
    const d::DiagnosisResult r = d::diagnose(model, real, c, seed, [](const std::string& l) { std::cerr << l << '\n'; }, explain,
                                             c.flow_values > 0 ? &flow : nullptr);
    std::filesystem::create_directories(out);
    d::write_report(r, out);
    const double face = model.runs().front().front().face_width;
    d::write_located_regions(out + "/regions.yaml", d::located_regions(r, face));
    for (const std::string& f : r.findings) std::cout << f << '\n';
    std::cout << "report: " << out << "/report.md, " << out << "/report.json (" << r.evaluations << " forward-model runs)\n";
  } catch (const std::exception& e) {
    std::cerr << "vf_diagnose: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
