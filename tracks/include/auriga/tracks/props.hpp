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

/// The lit lamp of a traffic light.
enum class LightState { Red, Yellow, Green };
/// How a traffic light chooses its lamp: fixed, or a timed cycle red -> green -> yellow -> red.
enum class LightMode { Red, Yellow, Green, Cycle };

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
  // Box: full extents; Sign: the face size (length x height) and the face centre's height.
  // 0 = the kind's default (resolve_prop_sizes): a box 0.40 x 0.20 x 0.15 m (a parked car's
  // size), a BFMC sign face 6 x 6 cm with its centre 20 cm above the ground, a traffic light
  // 24 cm tall.
  double length_m = 0.0;             // along the prop's x axis
  double width_m = 0.0;              // along the prop's y axis
  double height_m = 0.0;             // box height; sign: height of the face centre above the ground
  std::array<double, 3> color_rgb = {0.8, 0.2, 0.1};  // linear RGB 0..1 (boxes)
  SignType sign = SignType::Stop;    // Sign only
  std::string texture;               // Sign only: an RGBA image file; empty = the scene's artwork (official by default)
  // TrafficLight only: the lit lamp, fixed or cycling (red, then green, then yellow, repeat).
  LightMode light = LightMode::Red;
  std::array<double, 3> cycle_s = {4.0, 4.0, 1.0};  // s: red, green, yellow durations of the cycle
  double cycle_offset_s = 0.0;       // s: time into the cycle at t = 0
  // Placement along a road instead of world coordinates: when station_m >= 0, the scenario
  // puts the prop at this station and lateral offset from the road's centre, and yaw_rad is
  // taken relative to the road's heading there (x_m and y_m are then computed).
  double station_m = -1.0;           // m along the centerline; < 0 = use x_m, y_m as given
  double offset_m = 0.0;             // m from the road centre, left positive
};

template <class Ar>
void fields(Ar& ar, Prop& c) {
  ar.choice("kind", c.kind,
            {{"box", PropKind::Box}, {"sign", PropKind::Sign}, {"traffic_light", PropKind::TrafficLight}},
            "what the prop is");
  ar("id", c.id, "", 0, 1000000, "unique id, reported in contact events and labels");
  ar("station_m", c.station_m, "m", -1, 1e6, "place along the road at this station (< 0: use x_m, y_m)");
  ar("offset_m", c.offset_m, "m", -100, 100, "with station_m: offset from the road centre, left positive");
  ar("x_m", c.x_m, "m", -1e6, 1e6, "world x of the footprint centre (when station_m < 0)");
  ar("y_m", c.y_m, "m", -1e6, 1e6, "world y of the footprint centre (when station_m < 0)");
  ar("yaw_rad", c.yaw_rad, "rad", -7, 7, "orientation (relative to the road heading with station_m)");
  ar("length_m", c.length_m, "m", 0, 100, "box length / sign face width (0: box 0.40, sign 0.06)");
  ar("width_m", c.width_m, "m", 0, 100, "box width / sign face height (0: box 0.20, sign 0.06)");
  ar("height_m", c.height_m, "m", 0, 100, "box height / sign face centre height (0: box 0.15, sign 0.20)");
  ar("color_rgb", c.color_rgb, "", 0, 1, "box colour, linear RGB");
  ar.choice("sign", c.sign,
            {{"stop", SignType::Stop}, {"parking", SignType::Parking}, {"priority", SignType::Priority},
             {"crosswalk", SignType::Crosswalk}, {"highway_entrance", SignType::HighwayEntrance},
             {"highway_exit", SignType::HighwayExit}, {"roundabout", SignType::Roundabout},
             {"one_way", SignType::OneWay}, {"no_entry", SignType::NoEntry}},
            "sign type (sign props)");
  ar("texture", c.texture, "sign artwork: an RGBA image file; empty = the scene's sign_artwork");
  ar.choice("light", c.light,
            {{"red", LightMode::Red}, {"yellow", LightMode::Yellow}, {"green", LightMode::Green},
             {"cycle", LightMode::Cycle}},
            "traffic light: the lit lamp, or a timed cycle red -> green -> yellow");
  ar("cycle_s", c.cycle_s, "s", 0.01, 3600, "traffic light cycle: red, green, yellow durations");
  ar("cycle_offset_s", c.cycle_offset_s, "s", 0, 1e6, "traffic light: time into the cycle at t = 0");
}

/// The prop with every 0 size replaced by its kind's default.
Prop resolve_prop_sizes(Prop p);

/// The lit lamp of a traffic light at time t (s) of the run.
LightState light_state_at(const Prop& p, double t_s);

}  // namespace auriga::tracks
