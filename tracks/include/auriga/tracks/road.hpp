// Road geometry: a centerline of line / arc / clothoid primitives with arc-length
// parametrization, a lane layout with per-marking styles, and exact Frenet projection.
//
// Frames (REP-103): world x east, y north, z up; heading is measured from +x,
// counter-clockwise; positive curvature turns left; positive lateral offset is left.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "auriga/tracks/features.hpp"

namespace auriga::tracks {

/// A planar pose on the ground.
struct Pose2 {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // world frame
  double heading_rad = 0.0;                               // from +x, counter-clockwise
  bool operator==(const Pose2&) const = default;
};

/// The kind of one centerline primitive.
enum class SegmentKind { Line, Arc, Clothoid };

/// One centerline primitive. Curvature varies linearly with arc length from
/// `curvature_start_1pm` to `curvature_end_1pm`; a line has both zero, an arc both equal.
struct Segment {
  SegmentKind kind = SegmentKind::Line;
  double length_m = 1.0;             // arc length, > 0
  double curvature_start_1pm = 0.0;  // 1/m at the segment start, positive = left turn
  double curvature_end_1pm = 0.0;    // 1/m at the segment end
  bool operator==(const Segment&) const = default;

  static Segment line(double length_m);
  static Segment arc(double length_m, double curvature_1pm);
  static Segment clothoid(double length_m, double curvature_start_1pm, double curvature_end_1pm);
};

/// A point of the centerline in one segment's own parametrization.
struct CurvePoint {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // world frame
  double heading_rad = 0.0;    // unwrapped: continuous along the whole centerline
  double curvature_1pm = 0.0;  // 1/m, positive = left turn
};

/// A chain of primitives from a start pose. Closed centerlines wrap station modulo length.
/// Evaluation is exact to rounding for lines and arcs (closed form) and below 1e-12 m for
/// clothoids (5-point Gauss-Legendre from precomputed knots, <= 0.25 rad of turning apart).
class Centerline {
 public:
  Centerline() = default;
  /// Precomputes the start pose of every segment. `closed` marks a loop: the caller's
  /// geometry should end at the start pose (see `closure_error_m`).
  Centerline(Pose2 start, std::vector<Segment> segments, bool closed);

  double length_m() const { return length_m_; }
  bool closed() const { return closed_; }
  const Pose2& start() const { return start_; }
  const std::vector<Segment>& segments() const { return segments_; }
  /// Station where segment i begins.
  double segment_start_m(std::size_t i) const { return seg_start_s_[i]; }
  /// Index of the segment that holds station s (after wrapping / clamping).
  std::size_t segment_at(double s) const;

  /// Wraps s into [0, length) for a closed loop, clamps to [0, length] for an open route.
  double normalize_station(double s) const;
  /// Pose at station s; the heading is wrapped to (-pi, pi].
  Pose2 pose_at(double s) const;
  Eigen::Vector2d position_at(double s) const;
  /// Heading wrapped to (-pi, pi].
  double heading_at(double s) const;
  double curvature_at(double s) const;
  /// Point at local arc length u in [0, length] of segment i (unwrapped heading).
  CurvePoint evaluate(std::size_t i, double u) const;
  /// Pose at the end of the last segment (unwrapped heading).
  CurvePoint end_point() const;
  /// Largest |curvature| over all segments (0 for an empty or straight centerline).
  double max_abs_curvature_1pm() const;

  /// Distance between the end pose and the start pose (0 for a perfectly closed loop).
  double closure_error_m() const;
  bool operator==(const Centerline& o) const {
    return start_ == o.start_ && segments_ == o.segments_ && closed_ == o.closed_;
  }

 private:
  Pose2 start_;
  std::vector<Segment> segments_;
  std::vector<double> seg_start_s_;  // cumulative station at each segment start
  std::vector<Pose2> seg_start_pose_;  // unwrapped headings
  // clothoid knots: segment i has knots knot_begin_[i] .. knot_begin_[i+1]-1, spaced knot_step_[i]
  std::vector<Pose2> knots_;
  std::vector<std::size_t> knot_begin_;
  std::vector<double> knot_step_;
  double length_m_ = 0.0;
  bool closed_ = false;
};

/// How a marking is painted.
enum class MarkingStyle { Solid, Dashed, None };

/// One longitudinal marking.
struct Marking {
  MarkingStyle style = MarkingStyle::Solid;
  double width_m = 0.02;       // painted width
  double dash_on_m = 0.045;    // painted length of a dash (Dashed only)
  double dash_off_m = 0.045;   // gap between dashes (Dashed only)
  bool operator==(const Marking&) const = default;
};

/// Lanes across the road. Lanes are numbered from the right (0) to the left; markings
/// from the right edge (0) to the left edge (lane_count). The road's reference line
/// (the centerline) is the middle of the road.
struct LaneLayout {
  int lane_count = 2;            // number of lanes, 1..6
  double lane_width_m = 0.35;    // between the inner edges of the two markings of a lane
  int driving_lane = 0;          // lane the car drives in (0 = rightmost)
  std::vector<Marking> markings; // lane_count + 1 entries, right to left; empty = BFMC default
  bool operator==(const LaneLayout&) const = default;

  /// BFMC city road: solid edges, dashed centre, 2 cm lines, 4.5/4.5 cm dashes.
  static LaneLayout bfmc(int lane_count = 2);
  /// BFMC highway: 0.37 m lanes, 4 cm lines, 9/9 cm dashes.
  static LaneLayout highway(int lane_count = 2);

  /// Markings with defaults filled in (lane_count + 1 entries).
  std::vector<Marking> resolved_markings() const;
  /// Lateral offset of marking i's centre from the road centre (left positive).
  double marking_offset_m(int i) const;
  /// Lateral offset of lane j's centre from the road centre.
  double lane_center_offset_m(int j) const;
  /// Offset of the outer edge of the outermost markings (half the painted road width).
  double half_width_m() const;
};

/// Frenet coordinates of a point relative to the road.
struct Frenet {
  double station_m = 0.0;       // arc length along the centerline of the closest point
  double lateral_m = 0.0;       // signed offset from the driving lane's centre, left positive
  double road_lateral_m = 0.0;  // signed offset from the road's centerline
  double heading_rad = 0.0;     // road heading at the station
  double curvature_1pm = 0.0;   // centerline curvature at the station
  std::size_t segment = 0;      // index of the segment that holds the station
};

/// A polyline of one painted piece of a marking (a dash, or a whole solid line).
struct MarkingPiece {
  int marking = 0;                          // marking index (0 = right edge)
  double station_begin_m = 0.0;             // along the centerline
  double station_end_m = 0.0;
  double offset_m = 0.0;                    // centre's offset from the road centre (left +)
  double width_m = 0.0;                     // painted width
  MarkingStyle style = MarkingStyle::Solid; // of the marking where the piece lies
  std::vector<Eigen::Vector2d> left_edge;   // world points of the piece's left edge
  std::vector<Eigen::Vector2d> right_edge;  // same count, same stations
};

/// A road: centerline + lane layout + name + road features (features.hpp).
class Road {
 public:
  Road() = default;
  /// The features are taken as given; `validate_features(road.features(), road)` checks them.
  Road(Centerline centerline, LaneLayout layout, std::string name = "road", RoadFeatures features = {});

  const Centerline& centerline() const { return centerline_; }
  /// The road's layout (outside highway sections).
  const LaneLayout& layout() const { return layout_; }
  /// The layout at station s: the highway layout inside a highway section, else layout().
  const LaneLayout& layout_at(double s) const;
  /// Offset of the driving lane's centre from the road centre at station s (left +).
  double lane_offset_at(double s) const;
  const RoadFeatures& features() const { return features_; }
  /// The same road with other features.
  Road with_features(RoadFeatures features) const;
  const std::string& name() const { return name_; }
  double length_m() const { return centerline_.length_m(); }

  /// Exact projection onto the centerline (Newton on every primitive, clothoids included).
  /// With a hint (the previous station) the search starts there: amortized O(1).
  /// Without it a spatial index is used: O(log n).
  Frenet project(const Eigen::Vector2d& point, std::optional<double> hint_station_m = {}) const;

  /// World point at station s and lateral offset d from the road centre (left positive).
  Eigen::Vector2d point_at(double s, double road_lateral_m) const;
  /// Pose in the driving lane's centre at station s (heading along the road).
  Pose2 lane_pose_at(double s) const;

  /// Points along the curve offset by d from the centre, between stations s0 and s1,
  /// with chord error below max_chord_error_m.
  std::vector<Eigen::Vector2d> sample_offset(double road_lateral_m, double s0, double s1,
                                             double max_chord_error_m = 0.0005) const;
  /// Stations in [s0, s1] (unwrapped past the seam on a loop) fine enough that polylines at
  /// lateral offsets up to max_abs_offset_m have chord errors below max_chord_error_m; every
  /// segment boundary in between is included.
  std::vector<double> sample_stations(double s0, double s1, double max_chord_error_m,
                                      double max_abs_offset_m) const;
  /// Every painted piece of every marking (marking by marking, in station order); dashes
  /// placed exactly by station (a dash period starts at station 0). Inside highway sections
  /// the pieces follow the highway layout (offsets, widths, dashes), cut at the sections' ends.
  std::vector<MarkingPiece> marking_pieces(double max_chord_error_m = 0.0005) const;

  bool operator==(const Road& o) const {
    return centerline_ == o.centerline_ && layout_ == o.layout_ && name_ == o.name_ && features_ == o.features_;
  }

 private:
  Centerline centerline_;
  LaneLayout layout_;
  RoadFeatures features_;
  LaneLayout highway_layout_;             // the layout inside highway sections
  double highway_lane_offset_m_ = 0.0;    // its driving lane's centre from the road centre
  std::vector<std::pair<double, double>> highway_ranges_;  // [begin, end) stations, end may exceed length
  std::string name_ = "road";
  double lane_offset_m_ = 0.0;  // driving lane centre from the road centre (cached)
  struct Index;  // spatial index for hint-less projection
  static std::shared_ptr<const Index> build_index(const Centerline& centerline);
  std::shared_ptr<const Index> index_;
};

/// The tightest bend of a lane: where the curve at a lateral offset has its smallest radius.
struct TightestBend {
  double station_m = 0.0;   // centerline station of the smallest radius (infinite on a straight road: 0)
  double radius_m = 0.0;    // m, radius of the offset curve there (+infinity: no curvature at all)
  bool left = false;        // the bend turns left
};
/// The smallest radius of the curve `road_lateral_m` off the centerline (a lane's centre):
/// 1/|k| - d sign(k) at the largest curvature of every segment (curvature is linear along a
/// segment, so its ends). A curve folding on itself (d sign(k) >= 1/|k|) has radius 0.
TightestBend tightest_bend(const Road& road, double road_lateral_m);

/// Throws std::invalid_argument naming the field, its value and the rule, e.g.
/// "layout.lane_width_m = -0.1: must be in (0, 5]".
void validate(const LaneLayout& layout);
/// Throws std::invalid_argument naming the field ("marking.width_m = 0: must be in (0, 0.5]").
void validate(const Marking& marking);

/// Field list of a marking for the scenario loader.
template <class Ar>
void fields(Ar& ar, Marking& c) {
  ar.choice("style", c.style,
            {{"solid", MarkingStyle::Solid}, {"dashed", MarkingStyle::Dashed}, {"none", MarkingStyle::None}},
            "how the marking is painted");
  ar("width_m", c.width_m, "m", 0.001, 0.5, "painted width");
  ar("dash_on_m", c.dash_on_m, "m", 0.001, 100, "painted length of a dash (dashed only)");
  ar("dash_off_m", c.dash_off_m, "m", 0.001, 100, "gap between dashes (dashed only)");
}

/// Field list of a lane layout for the scenario loader.
template <class Ar>
void fields(Ar& ar, LaneLayout& c) {
  ar("lane_count", c.lane_count, "", 1, 6, "number of lanes");
  ar("lane_width_m", c.lane_width_m, "m", 0.05, 5, "lane width between the inner edges of its markings");
  ar("driving_lane", c.driving_lane, "", 0, 5, "lane the car drives in, 0 = rightmost");
  ar("markings", c.markings, "lane_count + 1 markings, right edge to left edge; empty = BFMC default");
}

}  // namespace auriga::tracks
