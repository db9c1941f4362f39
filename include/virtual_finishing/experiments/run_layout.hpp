// What a running experiment is made of, for recorders and viewers: which bodies are media of
// which type, which are workpieces or the sensor (and which wall is their surface), which walls
// are the machine. Experiments fill it in; the core itself needs none of it.
#pragma once

#include <string>
#include <vector>

#include "virtual_finishing/dem/types.hpp"

namespace vf::experiments {

// Bodies [first_body, first_body + count) are media of one type.
struct MediaGroup {
  std::string name;             // media type, e.g. "RS 11 G"
  double display_diameter = 0;  // m, diameter of the volume-equivalent sphere
  int first_body = 0;
  int count = 0;
  bool holds(int id) const { return id >= first_body && id < first_body + count; }  // a body id
};

// A workpiece or the force sensor: a free body with a meshed surface.
struct PieceInfo {
  std::string frame;            // its tf frame: "sensor", "workpiece_0", ...
  std::string type;             // "A", "B" or "sensor"
  int body = -1;
  int surface_wall = -1;        // the wall that is its surface (regions live on its mesh)
  std::string mesh_file;        // STL in the piece's own frame (cube centre, +z the measured face)
  // The piece's own frame in its body's principal frame (the engine moves the principal frame):
  // p_principal = frame_rotation * p_frame + frame_origin.
  dem::Vec3 frame_origin = dem::Vec3::Zero();       // m
  dem::Quat frame_rotation = dem::Quat::Identity();
};

// A machine wall (bowl, disc) or a calibration plate.
struct WallInfo {
  std::string frame;            // "world" for walls at rest, else its own frame ("disc")
  int wall = -1;
  std::string mesh_file;        // STL in world coordinates at t = 0 (empty for generated plates)
};

struct RunLayout {
  std::vector<MediaGroup> media;
  std::vector<PieceInfo> pieces;
  std::vector<WallInfo> walls;
};

}  // namespace vf::experiments
