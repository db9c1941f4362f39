#include "virtual_finishing/diagnose/contact_population.hpp"

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "virtual_finishing/dem/config_error.hpp"

namespace vf::diagnose {

using dem::ConfigError;

ContactPopulation merge_runs(const std::vector<ContactPopulation>& runs) {
  if (runs.empty()) throw ConfigError("merge_runs: no DEM run");
  ContactPopulation m = runs.front();
  m.sensor.clear();
  m.face.clear();
  m.simulated_time = 0;
  m.bodies_lost = 0;  // unknown (-1) if any run's is
  double contacts = 0;  // contact-body contacts, rate x time
  for (const ContactPopulation& p : runs) {
    m.sensor.insert(m.sensor.end(), p.sensor.begin(), p.sensor.end());
    m.face.insert(m.face.end(), p.face.begin(), p.face.end());
    if (p.faces != m.faces) throw ConfigError("merge_runs: runs with different numbers of measured faces");
    if (p.face_length != m.face_length) throw ConfigError("merge_runs: runs with different strips of the faces");
    m.simulated_time += p.simulated_time;
    contacts += p.contact_body_rate * p.simulated_time;
    if (m.bodies_lost >= 0) m.bodies_lost = p.bodies_lost < 0 ? -1 : m.bodies_lost + p.bodies_lost;
  }
  m.contact_body_rate = contacts / m.simulated_time;
  return m;
}

std::string lost_bodies_finding(const std::vector<ContactPopulation>& runs, const std::string& machine) {
  int losing = 0, lost = 0, unknown = 0;
  for (const ContactPopulation& p : runs) {
    if (p.bodies_lost > 0) ++losing, lost += p.bodies_lost;
    unknown += p.bodies_lost < 0 ? 1 : 0;
  }
  if (losing == 0) return "";
  std::ostringstream s;
  s << runs.front().setting << (machine.empty() ? "" : " (" + machine + ")") << ": " << losing << " of the " << runs.size()
    << " DEM runs lost bodies over the bowl's wall (" << lost
    << " in all, frozen below the machine for the rest of the run, dem.loss_depth; the log of the run that made"
    << " a population names them), so from then on their machine held less than was configured.";
  if (unknown > 0)
    s << " " << unknown << " of the runs, read from cache files written before this was counted, do not say.";
  return s.str();
}

namespace {

void write_population_to(const std::string& path, const ContactPopulation& p) {
  std::ofstream out(path);
  if (!out) throw ConfigError(path + ": cannot be written");
  out << std::setprecision(17);
  out << "# vf contact population 4\nsetting," << p.setting << "\nsimulated_time_s," << p.simulated_time
      << "\nface_width_m," << p.face_width << "\nfaces," << p.faces << "\ncontact_body_rate_hz," << p.contact_body_rate
      << "\nstiffness_rescale," << p.stiffness_rescale << "\nface_length_m," << p.face_length
      << "\nbodies_lost," << p.bodies_lost << '\n';
  out << "# sensor: on_contact_body,duration_s,peak_force_N,approach_speed_m_s,stiffness_N_m,effective_mass_kg,damping_ratio\n";
  for (const SensorContact& c : p.sensor)
    out << "s," << c.on_contact_body << ',' << c.duration << ',' << c.peak_force << ',' << c.approach_speed << ','
        << c.stiffness << ',' << c.effective_mass << ',' << c.damping_ratio << '\n';
  out << "# face: x_w_m,work_J,sliding_work_J,y_w_m\n";
  for (const FaceContact& c : p.face) out << "f," << c.x_w << ',' << c.work << ',' << c.sliding_work << ',' << c.y_w << '\n';
  if (!out) throw ConfigError(path + ": write failed");
}

}  // namespace

void write_population(const std::string& path, const ContactPopulation& p) {
  // Written to a temporary name and renamed, so an interrupted run never leaves half a
  // population in the cache for the next diagnosis to read.
  const std::string tmp = path + ".part";
  write_population_to(tmp, p);
  std::filesystem::rename(tmp, path);
}

ContactPopulation read_population(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot be opened");
  ContactPopulation p;
  std::string line;
  int number = 0;
  bool magic = false, has_faces = false;
  while (std::getline(in, line)) {
    ++number;
    // Version 3 is 4 without bodies_lost (unknown: -1).
    if (line.rfind("# vf contact population 4", 0) == 0 || line.rfind("# vf contact population 3", 0) == 0) magic = true;
    if (line.rfind("# vf contact population 1", 0) == 0 || line.rfind("# vf contact population 2", 0) == 0)
      throw ConfigError(path + ": a population of an older version (its face contacts have no position along the "
                               "face): delete it and the DEM stage runs again");
    if (line.empty() || line[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(number);
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    try {
      if (f[0] == "setting") p.setting = line.substr(8);
      else if (f[0] == "simulated_time_s" && f.size() == 2) p.simulated_time = std::stod(f[1]);
      else if (f[0] == "face_width_m" && f.size() == 2) p.face_width = std::stod(f[1]);
      else if (f[0] == "faces" && f.size() == 2) p.faces = std::stoi(f[1]), has_faces = true;
      else if (f[0] == "contact_body_rate_hz" && f.size() == 2) p.contact_body_rate = std::stod(f[1]);
      else if (f[0] == "stiffness_rescale" && f.size() == 2) p.stiffness_rescale = std::stod(f[1]);
      else if (f[0] == "face_length_m" && f.size() == 2) p.face_length = std::stod(f[1]);
      else if (f[0] == "bodies_lost" && f.size() == 2) p.bodies_lost = std::stoi(f[1]);
      else if (f[0] == "s" && f.size() == 8)
        p.sensor.push_back({f[1] == "1", std::stod(f[2]), std::stod(f[3]), std::stod(f[4]), std::stod(f[5]),
                            std::stod(f[6]), std::stod(f[7])});
      else if (f[0] == "f" && f.size() == 5)
        p.face.push_back({std::stod(f[1]), std::stod(f[2]), std::stod(f[3]), std::stod(f[4])});
      else throw ConfigError(where + ": unexpected line '" + line + "'");
    } catch (const std::logic_error&) {
      throw ConfigError(where + ": not a number in '" + line + "'");
    }
  }
  if (!magic) throw ConfigError(path + ": not a contact population file (no '# vf contact population 4' line)");
  if (!(p.simulated_time > 0)) throw ConfigError(path + ": simulated_time_s missing or not > 0");
  if (!has_faces || p.faces < 1) throw ConfigError(path + ": faces missing or not >= 1 (a population of an older version)");
  return p;
}

}  // namespace vf::diagnose
