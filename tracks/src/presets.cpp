// Built-in roads of the paper's scenarios.
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "auriga/tracks/generator.hpp"
#include "geometry.hpp"

namespace auriga::tracks {

namespace {

constexpr double kPi = std::numbers::pi;

// stadium: straight, half turn, straight, half turn (start at the beginning of a straight)
Road stadium(const std::string& name, double straight_m, double radius_m, double clothoid_m) {
  std::vector<Segment> segs;
  segs.push_back(Segment::line(straight_m));
  detail::append_turn(segs, radius_m, kPi, clothoid_m);
  segs.push_back(Segment::line(straight_m));
  detail::append_turn(segs, radius_m, kPi, clothoid_m);
  return Road(Centerline(Pose2{}, std::move(segs), true), LaneLayout::bfmc(), name);
}

Road oval() { return stadium("oval", 3.0, 1.5, 0.4); }

// the paper's Fig. 8 course: straight, curve, straight, curve, 25 m in all, so that 50 s at
// 0.5 m/s covers one lap; each half turn is pi R + clothoid long
Road paper_fig8() {
  const double radius = 1.2, clothoid = 0.4;
  const double straight = 0.5 * (25.0 - 2.0 * (kPi * radius + clothoid));
  return stadium("paper_fig8", straight, radius, clothoid);
}

// five left turns of decreasing radius (1.0, 0.8, 0.6, 0.5, 0.4 m) between straights,
// closed exactly by adjusting the straights
Road sharp_turns() {
  const double radii[5] = {1.0, 0.8, 0.6, 0.5, 0.4};
  const double angles_deg[5] = {90.0, 90.0, 60.0, 60.0, 60.0};
  std::vector<detail::LoopPiece> pieces;
  for (int i = 0; i < 5; ++i) {
    pieces.push_back({true, 2.5, {}});
    detail::LoopPiece turn;
    detail::append_turn(turn.segments, radii[i], angles_deg[i] * kPi / 180.0, 0.2);
    pieces.push_back(std::move(turn));
  }
  if (!detail::close_with_straights(pieces)) throw std::logic_error("sharp_turns: cannot close");
  return Road(Centerline(Pose2{}, detail::flatten_from_mid_first(pieces), true), LaneLayout::bfmc(),
              "sharp_turns");
}

}  // namespace

std::vector<std::string> preset_names() { return {"oval", "paper_fig8", "sharp_turns"}; }

Road preset(const std::string& name) {
  if (name == "oval") return oval();
  if (name == "paper_fig8") return paper_fig8();
  if (name == "sharp_turns") return sharp_turns();
  std::ostringstream os;
  os << "preset = '" << name << "': unknown preset (known:";
  for (const auto& n : preset_names()) os << " " << n;
  os << ")";
  throw std::invalid_argument(os.str());
}

}  // namespace auriga::tracks
