#include "virtual_finishing/diagnose/located_regions.hpp"

#include <fstream>
#include <iomanip>

#include "virtual_finishing/dem/config_error.hpp"
#include "virtual_finishing/dem/yaml_reader.hpp"

namespace vf::diagnose {

LocatedRegions located_regions(const DiagnosisResult& r, double face_width) {
  LocatedRegions l;
  l.best = r.best;
  l.findings = r.findings;
  l.face_width = face_width;
  for (const Difference& b : r.before.differences) {
    LocatedRegion g{b.real.setting, b.real.name, b.real.part, b.real.x_lo, b.real.x_hi, b.real.value, b.sim.value, b.z, 0, b.significant};
    for (const Difference& a : r.after.differences)
      if (a.real.key() == b.real.key()) g.z_after = a.z;
    l.regions.push_back(g);
  }
  return l;
}

void write_located_regions(const std::string& path, const LocatedRegions& l) {
  std::ofstream out(path);
  if (!out) throw dem::ConfigError(path + ": cannot be written");
  auto quote = [](const std::string& t) {
    std::string o = "\"";
    for (char c : t) o += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return o + "\"";
  };
  out << std::setprecision(8) << "# Located differences of a diagnosis (vf_diagnose); x in m across the measured face.\n"
      << "diagnosis:\n  best: " << quote(l.best) << "\n  face_width: " << l.face_width << "\n  findings:\n";
  for (const std::string& f : l.findings) out << "    - " << quote(f) << '\n';
  out << "  regions:\n";
  for (const LocatedRegion& g : l.regions)
    out << "    - {setting: " << quote(g.setting) << ", observable: " << g.observable << ", part: " << g.part
        << ", x_lo: " << g.x_lo << ", x_hi: " << g.x_hi << ", recorded: " << g.recorded << ", simulated: " << g.simulated
        << ", z: " << g.z << ", z_after: " << g.z_after << ", significant: " << (g.significant ? "true" : "false") << "}\n";
}

LocatedRegions read_located_regions(const std::string& path) {
  const dem::YamlReader root = dem::YamlReader::open(path);
  const dem::YamlReader d = root.child("diagnosis");
  LocatedRegions l;
  l.best = d.text("best");
  l.face_width = d.positive("face_width");
  const dem::YamlReader f = d.child("findings");
  for (std::size_t i = 0; i < f.size(); ++i) l.findings.push_back(f.node()[i].as<std::string>());
  const dem::YamlReader rs = d.child("regions");
  for (std::size_t i = 0; i < rs.size(); ++i) {
    const dem::YamlReader g = rs.item(i);
    l.regions.push_back({g.text("setting"), g.text("observable"), g.text("part"), g.number("x_lo"), g.number("x_hi"),
                         g.number("recorded"), g.number("simulated"), g.number("z"), g.number("z_after"),
                         g.flag("significant", false)});
  }
  return l;
}

}  // namespace vf::diagnose
