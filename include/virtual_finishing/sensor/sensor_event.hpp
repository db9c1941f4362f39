// One contact seen by the sensor: a run of consecutive samples at or above the threshold.
#pragma once

namespace vf::sensor {

struct SensorEvent {
  double start_time;  // s, time of the first sample of the run
  double duration;    // s, samples in the run / sample rate
  double peak_force;  // N, largest sample force of the run
  double impulse;     // N s, sum of the sample forces / sample rate
};

}  // namespace vf::sensor
