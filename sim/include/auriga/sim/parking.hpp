// The parking run judged against the truth (issue 14): where the car stood when the stack said
// "parked" (offset from the bay's centre line, heading, clear of both neighbours), how long it
// took, how often it changed direction, the least clearance to any parked car, the exit and the
// contacts; and the paper's Figs. 11 (roadside depth map) and 12 (the manoeuvre's path).
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "auriga/sim/recorder.hpp"
#include "auriga/stack/parking.hpp"
#include "auriga/tracks/features.hpp"
#include "auriga/tracks/props.hpp"
#include "auriga/tracks/road.hpp"

namespace auriga::sim {

/// A rectangle on the ground (world frame): centre, heading, full length and width.
struct Footprint {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0, length_m = 0.0, width_m = 0.0;
  std::array<std::array<double, 2>, 4> corners() const;
};
/// Least distance between two rectangles (0 when they overlap).
double footprint_distance(const Footprint& a, const Footprint& b);

/// The car's outline and the bays' place, for the judge.
struct ParkingJudgeConfig {
  double body_length_m = 0.40;     // vehicle chassis box
  double body_width_m = 0.19;
  double body_centre_x_m = 0.13;   // box centre ahead of the vehicle origin (rear axle)
  double bay_lateral_m = -0.555;   // bay centre line from the road centre (left positive)
  double bay_length_m = 0.765;
  double bay_depth_m = 0.35;
};
/// From the road's layout: one lane width and one marking beyond the driving lane's centre,
/// on its right (BFMC bays).
ParkingJudgeConfig parking_judge_config(const tracks::Road& road, double body_length_m, double body_width_m,
                                        double body_centre_x_m);

/// Follows a run tick by tick.
class ParkingJudge {
 public:
  ParkingJudge(const ParkingJudgeConfig& c, const tracks::Road& road, const std::vector<tracks::Prop>& props);
  /// One control tick: truth pose, the stack's parking phase, this tick's events.
  void update(const TickRecord& r, stack::ParkingPhase phase);
  Metrics::Parking metrics() const;

  /// Fig. 11: the stack's depth map (raw and interpolated, mm; out of range at 2000) against
  /// its distance, the true extents of the parked cars in the same frame, and the chosen gap.
  void write_fig11(const stack::ParkingSequence& seq, const std::filesystem::path& png, const std::string& title) const;
  /// Fig. 12: the path through the zone (x-y), bays and cars drawn, direction changes marked.
  void write_fig12(const std::filesystem::path& png, const std::string& title) const;
  bool requested() const { return requested_; }

 private:
  Footprint body(const TickRecord& r) const;
  ParkingJudgeConfig c_;
  const tracks::Road& road_;
  std::vector<Footprint> cars_;     // box props: the parked cars
  std::vector<int> car_ids_;
  std::vector<tracks::StationBox> bays_;   // the road's parking bays (empty: none)
  bool requested_ = false;
  double request_x_ = 0.0, request_y_ = 0.0, request_heading_ = 0.0;  // the stack's road-frame origin, truth
  std::string last_phase_;
  Metrics::Parking m_;
  double t_reverse_ = -1.0;
  int last_sign_ = 0;
  bool parked_seen_ = false;
  bool exit_contact_ = false;
  bool leaving_ = false;            // "done" seen, the car not yet clear of the parked cars
  struct PathPoint {
    double x, y, yaw;
    bool reverse;
    bool maneuvering;   // after the stop before reversing
  };
  std::vector<PathPoint> path_;
  std::vector<std::array<double, 2>> turns_;   // direction changes (world x, y)
  TickRecord parked_at_;
};

}  // namespace auriga::sim
