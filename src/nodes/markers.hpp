// rviz markers of a session, made from its messages (live or replayed from a bag): machine and
// piece meshes, media as one list marker per type (usable with 20,000 bodies), the contacts on
// the pieces, the sensor force, and the dRa map on the workpiece face.
#pragma once

#include <string>
#include <vector>

#include <visualization_msgs/MarkerArray.h>

#include "virtual_finishing/ContactEvents.h"
#include "virtual_finishing/MediaState.h"
#include "virtual_finishing/SceneLayout.h"
#include "virtual_finishing/SensorSamples.h"
#include "virtual_finishing/SurfaceMap.h"
#include "virtual_finishing/diagnose/located_regions.hpp"

namespace vf::nodes {

// Latched meshes of the walls (in their frames) and of the pieces (frame-locked to them).
visualization_msgs::MarkerArray scene_markers(const virtual_finishing::SceneLayout& layout);
visualization_msgs::MarkerArray media_markers(const virtual_finishing::MediaState& media);
// Contact points of one batch, per piece, coloured by peak normal force (up to `force_scale` N).
visualization_msgs::MarkerArray contact_markers(const virtual_finishing::ContactEvents& contacts, double force_scale);
// The largest force of a sample batch as text and a bar on the contact body.
visualization_msgs::MarkerArray sensor_markers(const virtual_finishing::SensorSamples& samples, double threshold);
// The dRa layer as coloured cells on the surface (0 .. 100 %).
visualization_msgs::MarkerArray map_markers(const virtual_finishing::SurfaceMap& map);
// A diagnosis on the bodies: each dRa interval of `setting` as a strip across the measured face of
// `workpiece_frame` (red: the recording removed more than the simulation, blue: less; opaque where
// the difference is beyond the uncertainty), the force findings as text above `sensor_frame`, and
// the verdict.
visualization_msgs::MarkerArray diagnosis_markers(const diagnose::LocatedRegions& d, const std::string& setting,
                                                  const std::string& workpiece_frame, const std::string& sensor_frame);

}  // namespace vf::nodes
