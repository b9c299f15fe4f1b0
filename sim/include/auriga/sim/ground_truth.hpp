// Ground truth from the road model at every tick: the camera ground point's station,
// signed lateral offset from the driving lane's centre and heading error, and
// lane-departure events when a wheel's contact point crosses a tracked marking.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "auriga/tracks/road.hpp"

namespace auriga::sim {

/// Where the ground truth is measured.
struct GroundTruthConfig {
  double camera_x_m = 0.25;   // camera ground point ahead of the rear axle (vehicle frame), near the front axle
  double camera_y_m = 0.0;    // camera ground point to the left of the vehicle's centre line
};

template <class Ar>
void fields(Ar& ar, GroundTruthConfig& c) {
  ar("camera_x_m", c.camera_x_m, "m", -5, 5, "camera ground point ahead of the rear axle");
  ar("camera_y_m", c.camera_y_m, "m", -5, 5, "camera ground point left of the centre line");
}

void validate(const GroundTruthConfig& c, std::string_view section = "ground_truth");

/// The truth at one tick.
struct GroundTruth {
  bool valid = false;              // false without a road
  double station_m = 0.0;          // of the camera ground point
  double lateral_m = 0.0;          // from the driving lane's centre, left positive (the paper's midline error)
  double road_lateral_m = 0.0;     // from the road's centerline
  double heading_error_rad = 0.0;  // vehicle yaw minus road heading, wrapped to (-pi, pi]
  double curvature_1pm = 0.0;      // road curvature at the station
  std::array<double, 4> wheel_road_lateral_m{};  // each wheel contact point from the road centre
  bool in_lane = true;             // every wheel between the driving lane's two markings
};

/// A wheel's contact point crossed a marking's centre line.
struct LaneDepartureEvent {
  std::int64_t tick = 0;
  double t_s = 0.0;
  int wheel = 0;           // WheelIndex: 0 FL, 1 FR, 2 RL, 3 RR
  int marking = 0;         // marking index, 0 = right edge of the road
  bool outer = false;      // an edge of the road (not a lane divider)
  bool leftward = false;   // crossed towards the left
};

/// Tracks the projection station (hint) and the wheels' sides of the markings.
class GroundTruthTracker {
 public:
  /// Tracked markings: both road edges, the centre marking (even lane counts) and the two
  /// markings of the driving lane.
  GroundTruthTracker(tracks::Road road, const GroundTruthConfig& config);

  /// Updates the truth for the vehicle's base pose (x, y, yaw) and the four wheel contact points.
  const GroundTruth& update(std::int64_t tick, double t_s, const Eigen::Vector2d& base_xy, double yaw_rad,
                            const std::array<Eigen::Vector2d, 4>& wheel_contacts);
  const GroundTruth& truth() const { return truth_; }
  /// Departures found by the last update (wheel order, then marking order).
  const std::vector<LaneDepartureEvent>& new_departures() const { return new_departures_; }
  const std::vector<int>& tracked_markings() const { return markings_; }
  const tracks::Road& road() const { return road_; }

 private:
  tracks::Road road_;
  GroundTruthConfig c_;
  std::vector<int> markings_;
  std::vector<double> marking_offsets_m_;
  int lane_right_ = 0, lane_left_ = 1;  // markings bounding the driving lane
  std::optional<double> hint_;
  std::array<std::optional<double>, 4> wheel_hint_;
  bool first_ = true;
  GroundTruth truth_;
  std::vector<LaneDepartureEvent> new_departures_;
};

}  // namespace auriga::sim
