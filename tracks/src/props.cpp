// Prop helpers: sign names and traffic-light timing.
#include <cmath>

#include "auriga/tracks/props.hpp"

namespace auriga::tracks {

const std::array<const char*, 9>& sign_type_names() {
  static const std::array<const char*, 9> names = {"stop",         "parking",    "priority",
                                                   "crosswalk",    "highway_entrance", "highway_exit",
                                                   "roundabout",   "one_way",    "no_entry"};
  return names;
}

Prop resolve_prop_sizes(Prop p) {
  switch (p.kind) {
    case PropKind::Box:
      if (p.length_m <= 0) p.length_m = 0.40;
      if (p.width_m <= 0) p.width_m = 0.20;
      if (p.height_m <= 0) p.height_m = 0.15;
      break;
    case PropKind::Sign:
      if (p.length_m <= 0) p.length_m = 0.06;
      if (p.width_m <= 0) p.width_m = 0.06;
      if (p.height_m <= 0) p.height_m = 0.20;
      break;
    case PropKind::TrafficLight:
      if (p.length_m <= 0) p.length_m = 0.05;
      if (p.width_m <= 0) p.width_m = 0.05;
      if (p.height_m <= 0) p.height_m = 0.24;  // BFMC: 24 cm tall
      break;
  }
  return p;
}

LightState light_state_at(const Prop& p, double t_s) {
  switch (p.light) {
    case LightMode::Red: return LightState::Red;
    case LightMode::Yellow: return LightState::Yellow;
    case LightMode::Green: return LightState::Green;
    case LightMode::Cycle: break;
  }
  // red -> green -> yellow -> red
  const double period = p.cycle_s[0] + p.cycle_s[1] + p.cycle_s[2];
  double u = std::fmod(t_s + p.cycle_offset_s, period);
  if (u < 0) u += period;
  if (u < p.cycle_s[0]) return LightState::Red;
  if (u < p.cycle_s[0] + p.cycle_s[1]) return LightState::Green;
  return LightState::Yellow;
}

}  // namespace auriga::tracks
