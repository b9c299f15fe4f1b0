#include "auriga/sim/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "config_check.hpp"

namespace auriga::sim {

void validate(const GroundTruthConfig& c, std::string_view s) {
  detail::require_in(s, "camera_x_m", c.camera_x_m, -5.0, 5.0);
  detail::require_in(s, "camera_y_m", c.camera_y_m, -5.0, 5.0);
}

namespace {
double wrap(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}
}  // namespace

GroundTruthTracker::GroundTruthTracker(tracks::Road road, const GroundTruthConfig& config)
    : road_(std::move(road)), c_(config) {
  validate(config);
  const auto& layout = road_.layout();
  const int n = layout.lane_count;
  lane_right_ = layout.driving_lane;
  lane_left_ = layout.driving_lane + 1;
  std::vector<int> m = {0, n, lane_right_, lane_left_};
  if (n % 2 == 0) m.push_back(n / 2);
  std::sort(m.begin(), m.end());
  m.erase(std::unique(m.begin(), m.end()), m.end());
  markings_ = m;
  for (int i : markings_) marking_offsets_m_.push_back(layout.marking_offset_m(i));
}

const GroundTruth& GroundTruthTracker::update(std::int64_t tick, double t_s, const Eigen::Vector2d& base_xy,
                                              double yaw_rad, const std::array<Eigen::Vector2d, 4>& wheels) {
  new_departures_.clear();
  const Eigen::Vector2d fwd(std::cos(yaw_rad), std::sin(yaw_rad)), left(-fwd.y(), fwd.x());
  const Eigen::Vector2d cam = base_xy + c_.camera_x_m * fwd + c_.camera_y_m * left;
  const tracks::Frenet f = road_.project(cam, hint_);
  hint_ = f.station_m;

  GroundTruth g;
  g.valid = true;
  g.station_m = f.station_m;
  g.lateral_m = f.lateral_m;
  g.road_lateral_m = f.road_lateral_m;
  g.heading_error_rad = wrap(yaw_rad - f.heading_rad);
  g.curvature_1pm = f.curvature_1pm;
  const double lo = road_.layout().marking_offset_m(lane_right_);
  const double hi = road_.layout().marking_offset_m(lane_left_);
  for (int w = 0; w < 4; ++w) {
    // each wheel keeps its own hint: the projection then starts next to the answer
    const tracks::Frenet fw = road_.project(wheels[w], wheel_hint_[w] ? wheel_hint_[w] : hint_);
    wheel_hint_[w] = fw.station_m;
    const double d = fw.road_lateral_m;
    g.wheel_road_lateral_m[w] = d;
    // inside a highway section the lane is the highway layout's
    const tracks::LaneLayout& at = road_.layout_at(fw.station_m);
    const bool local = &at != &road_.layout();
    if (local ? (d < at.marking_offset_m(lane_right_) || d > at.marking_offset_m(lane_left_)) : (d < lo || d > hi))
      g.in_lane = false;
    if (first_) continue;
    const double prev = truth_.wheel_road_lateral_m[w];
    for (std::size_t k = 0; k < markings_.size(); ++k) {
      const double m = local ? at.marking_offset_m(markings_[k]) : marking_offsets_m_[k];
      const bool was_left = prev > m, is_left = d > m;
      if (was_left == is_left) continue;
      const int idx = markings_[k];
      new_departures_.push_back(LaneDepartureEvent{tick, t_s, w, idx,
                                                   idx == 0 || idx == road_.layout().lane_count, is_left});
    }
  }
  first_ = false;
  truth_ = g;
  return truth_;
}

}  // namespace auriga::sim
