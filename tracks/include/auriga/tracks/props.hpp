// Static things placed in the world beside the road: signs, obstacles, traffic lights.
// Shared by render/ (what the camera sees) and sim/ (what collides and what ToF rays hit).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace auriga::tracks {

/// The nine BFMC sign types.
enum class SignType {
  Stop, Parking, Priority, Crosswalk, HighwayEntrance, HighwayExit, Roundabout, OneWay, NoEntry
};

/// File-name style names ("stop", "highway_entrance", ...), in SignType order.
const std::array<const char*, 9>& sign_type_names();

/// What a prop is.
enum class PropKind {
  Box,           // an obstacle: a parked car, a wall, a block (collides, reflects ToF rays)
  Sign,          // a sign face on a pole (the pole collides; the face is what the camera sees)
  TrafficLight   // a pole with three lamps
};

/// One static prop. Its pose is on the ground: (x_m, y_m) is the footprint centre,
/// yaw_rad its orientation (for a sign: the direction its face points).
struct Prop {
  PropKind kind = PropKind::Box;
  int id = 0;                        // unique per scenario; reported in contact events and labels
  double x_m = 0.0;                  // world position of the footprint centre
  double y_m = 0.0;
  double yaw_rad = 0.0;              // from +x, counter-clockwise
  // Box: full extents; Sign / TrafficLight: the face size (length x height) and pole height.
  double length_m = 0.4;             // along the prop's x axis
  double width_m = 0.2;              // along the prop's y axis
  double height_m = 0.15;            // box height; sign: height of the face centre above the ground
  std::array<double, 3> color_rgb = {0.8, 0.2, 0.1};  // linear RGB 0..1 (boxes)
  SignType sign = SignType::Stop;    // Sign only
  std::string texture;               // Sign only: an RGBA image file; empty = built-in artwork
};

}  // namespace auriga::tracks
