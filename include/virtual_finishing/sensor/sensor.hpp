// The emulated wireless force sensor (SPEC 7), ROS-free: everything in one include.
//
//   force on the contact body --FrontEnd--> ADC counts --EventDetector--> contacts
//        (summed over all media,            |                              |
//         one load cell)                    +--SdLogWriter--> SD log        +--MeasurementSeries--> 6 x 30 s summaries
//
// FrontEnd: contact body dynamics (damped resonance, static gain 1), its own random oscillation,
// amplifier noise, 10-bit ADC with clipping (front_end.hpp). EventDetector and the SD log work on
// counts alone, so real logs (read_sd_log) go through the same detection as emulated ones.
#pragma once

#include "virtual_finishing/sensor/event_detector.hpp"
#include "virtual_finishing/sensor/front_end.hpp"
#include "virtual_finishing/sensor/measurement_series.hpp"
#include "virtual_finishing/sensor/resonator.hpp"
#include "virtual_finishing/sensor/sd_log.hpp"
#include "virtual_finishing/sensor/sensor_config.hpp"
#include "virtual_finishing/sensor/sensor_event.hpp"
