// The observables a recording holds, computed the same way from real recordings and from the
// simulation: per setting, contact-event statistics of each 30 s measurement (event rate; peak
// force mean, median and the shape of its distribution; mean duration; median impulse; how impulse
// grows with peak across events; the share of events following another within the follow-up gap)
// and the drift of the mean peak over the process time; impulse / peak of the primary impacts
// within fixed bands of peak force (how long a pulse of a given strength lasts: set by the contact
// law and the instrument, not by how fast or how often media arrive, so it does not vary with the
// DEM run as rates and peaks do); and the dRa profile along x_w in analysis intervals.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "virtual_finishing/sensor/sensor_event.hpp"

namespace vf::diagnose {

// One measurement window of contact events.
struct ForceWindow {
  double process_time_h = 0;     // h, when in the process it was taken
  double duration = 0;           // s
  int replicate = -1;            // -1: a real measurement; >= 0: the simulation replicate it came from
  std::vector<sensor::SensorEvent> events;
};

// A dRa profile across the measured face: one row per repetition (real) or replicate (simulation).
struct Profile {
  std::vector<double> x_w;                 // m, position of each value
  std::vector<std::vector<double>> dra;    // %, [row][position]
  bool replicates = false;                 // rows are simulation replicates, not measured repetitions
  std::vector<double> expected;            // %, simulation: the value at each position (all DEM runs'
                                           //   contacts together); the rows give its uncertainty
  std::vector<double> contacts_near;       // -, simulation: those face contacts within a kernel width
                                           //   of each position
  std::vector<double> unreached;           // -, simulation: 1 where no medium reaches the face: no face
                                           //   contact of any DEM run within a kernel width, and outside
                                           //   the span of x_w they cover (next to variant B's adapters
                                           //   spheres cannot touch the face); media machine it not at all
};

struct SettingData {
  std::string setting;           // e.g. "RS 11 G 140"
  std::vector<ForceWindow> windows;
  Profile profile;
  int dem_runs = 0;              // simulation: the DEM runs its replicates came from (round robin)
};

// How the recordings are analysed (config/diagnose.yaml, replay:).
struct Analysis {
  double interval = 0.002;                              // m, analysis interval of the dRa profile
  std::vector<double> peak_bands = {0.5, 1.5, 4, 10, 25};  // N, edges of the impulse / peak bands
  double impact_max_duration = 1e-3;                    // s, events at most this long are impacts in
                                                        //   the bands (longer: media pressed by the bed)
  double min_face_contacts = 5;                         // -, a simulated dRa interval whose positions have
                                                        //   fewer face contacts near them (mean) is not
                                                        //   compared: too few to resolve it; unless media
                                                        //   reach none of them (Profile::unreached)
  double min_reach_contacts = 50;                       // -, face contacts of all DEM runs needed before
                                                        //   their span says where media reach the face
  double follow_up_gap = 1e-3;                          // s, an event starting within this of the end
                                                        //   of the one before follows it (ringing)
};

// One observable of one setting with its uncertainty.
struct Observable {
  std::string setting, name, unit;
  std::string part;              // "force" or "roughness"
  double x_lo = 0, x_hi = 0;     // m, the x_w interval (roughness observables), [x_lo, x_hi); x_lo = x_hi
                                 //   holds the one position x_lo (the face's end)
  double value = 0;              // mean over windows / repetitions / replicates
  double se = 0;                 // standard error of value (replicates: their spread, see below)
  double spread = 0;             // scatter of one window / repetition (standard deviation)
  int n = 0;                     // windows, repetitions or replicates
  bool beyond_reach = false;     // simulated dRa where no medium reaches (Profile::unreached): certain
  double dof = INFINITY;         // -, degrees of freedom of se^2 (six windows: five; DEM runs: runs - 1)
  std::string key() const;       // setting|name|interval: what a comparison matches on
  std::string interval_text() const;  // "18..20 mm", or "20 mm" for one position
};

// Observables of one setting. Real data: se = spread / sqrt(n). Simulation replicates each
// resampled the population of one DEM run, so the spread of the replicate means is the
// uncertainty one finite DEM run leaves, and the mean over `dem_runs` runs has se = that spread
// / sqrt(dem_runs).
// A simulated profile's value is its `expected` row; its se comes from the replicate rows. A
// recorded profile's se is pooled over the setting's intervals (see observables.cpp).
std::vector<Observable> observables(const SettingData& d, const Analysis& analysis);

}  // namespace vf::diagnose
