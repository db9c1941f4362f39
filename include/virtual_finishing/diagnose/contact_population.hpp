// What a simulation run of one setting leaves for the diagnosis: the media contacts on the
// sensor and on the workpiece's measured face, each with what is needed to replay it through
// another contact law, another instrument or another roughness model (replay.hpp).
//
// A DEM run of the reduced machine lasts a second or so; the study's measurements last 6 x 30 s.
// The population stands for the process: its contacts are drawn again (with replacement) at the
// rate the run saw, which is how a short run's contact statistics are extended to long windows.
#pragma once

#include <string>
#include <vector>

namespace vf::diagnose {

// One media contact on the force sensor's surface, as the contact law saw it.
struct SensorContact {
  bool on_contact_body = false;  // touched the contact body region (else elsewhere on the case)
  double duration = 0;           // s
  double peak_force = 0;         // N, largest F_n
  double approach_speed = 0;     // m/s, normal speed at first touch: sqrt(2 W_loading / m*)
  double stiffness = 0;          // k_n, N/m, of the DEM run (see ContactPopulation::stiffness_rescale)
  double effective_mass = 0;     // m*, kg
  double damping_ratio = 0;      // zeta, -
};

// One media contact on the workpiece's measured face.
struct FaceContact {
  double x_w = 0;                // m, position across the face, 0 .. face width
  double work = 0;               // J, W_c = loading work (SPEC 9)
  double sliding_work = 0;       // J, friction work: integral of |F_t| |slip velocity| dt
  double y_w = 0;                // m, position along the face (variant B: along the channel), 0 .. face width
};

struct ContactPopulation {
  std::string setting;           // name of the setting, e.g. "RS 11 G 140"
  double simulated_time = 0;     // s, time the contacts were collected over
  std::vector<SensorContact> sensor;
  std::vector<FaceContact> face;
  double face_width = 0;         // m, extent of x_w (the measured face's edge)
  double face_length = 0;        // m, extent along y of the strip of the faces whose contacts `face`
                                 //   holds (0: the whole face, face_width)
  int faces = 1;                 // -, measured faces the face contacts came from (workpieces in the run)
  // Contacts per second on the contact body: all contacts on the case times the contact body's
  // share of the case's area (the sensor tumbles, so every face meets the flow; counting the few
  // contacts of the 10 mm body itself would leave the rate to chance in a short run).
  double contact_body_rate = 0;  // 1/s
  // f_k of the baseline / f_k of the DEM run: the reduced machine runs stiffer where a soft bed
  // of few media would let the sensor sink (f_k 1e-3); arrivals barely depend on f_k, the
  // pulses are replayed at the baseline's stiffness.
  double stiffness_rescale = 1;  // -
  // Bodies the run lost over the bowl's wall (dem.loss_depth; the reduced machine's thin bed throws
  // media out at high speed), summed over merged runs; -1: not recorded (a file written before it was).
  int bodies_lost = -1;          // -
};

// Several DEM runs of one setting as one population (their contacts together, over their total
// time): the generator's truth stands for a long process, not for one short run.
ContactPopulation merge_runs(const std::vector<ContactPopulation>& runs);

// A sentence for the report when some of a setting's DEM runs lost bodies over the bowl's wall
// ("" when none did): a machine that lost media (or a piece) is not the one that was configured.
// `machine` (optional) names the machine when it is not the baseline's (put in brackets after the
// setting's name).
std::string lost_bodies_finding(const std::vector<ContactPopulation>& runs, const std::string& machine = "");

// CSV files (one per population) so that the DEM stage is run once per baseline and seed.
void write_population(const std::string& path, const ContactPopulation& p);
// Throws ConfigError naming the file and line for a malformed file.
ContactPopulation read_population(const std::string& path);

}  // namespace vf::diagnose
