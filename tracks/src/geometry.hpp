// Internal helpers of tracks/: angle wrapping, clothoid quadrature, loop construction.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "auriga/tracks/road.hpp"

namespace auriga::tracks::detail {

/// Angle wrapped to (-pi, pi].
double wrap_angle(double a);
/// validate(LaneLayout / Marking) with a key path prefix ("generator.layout").
void validate_layout(const LaneLayout& layout, const std::string& path);
void validate_marking(const Marking& marking, const std::string& path);

/// sin(x)/x, accurate near 0.
double sinc(double x);
/// Integral of (cos, sin)(heading + k t + c t^2 / 2) over [0, t]; exact while the phase
/// change over [0, t] stays below ~0.3 rad.
Eigen::Vector2d clothoid_displacement(double heading, double k, double c, double t);

/// A turn: clothoid from 0 to 1/R, arc, clothoid back to 0; `angle_rad` signed (+ left).
/// When the turn is too short for two clothoids of `clothoid_m`, the clothoids shrink and
/// the arc vanishes.
void append_turn(std::vector<Segment>& out, double radius_m, double angle_rad, double clothoid_m);

/// One piece of a loop under construction: a straight of adjustable length, or fixed segments.
struct LoopPiece {
  bool straight = false;
  double length_m = 0.0;           // straight only
  std::vector<Segment> segments;   // fixed pieces only
};

/// Changes the straights' lengths (least-norm) so that the chain, started at the origin with
/// heading 0, ends where it starts. The pieces' total turning must be a multiple of 2 pi.
/// Returns false when the straights cannot close it (parallel or missing).
bool close_with_straights(std::vector<LoopPiece>& pieces);

/// Segments of the pieces, starting in the middle of the first piece (a straight).
std::vector<Segment> flatten_from_mid_first(const std::vector<LoopPiece>& pieces);

/// True when no two parts of the centerline that are not neighbours along it come closer
/// than `clearance_m` (checked on samples every `step_m`, with that step added as
/// tolerance). Neighbours: within the arc length along which a circle of the road's
/// smallest radius keeps its chord below the clearance.
bool self_clear(const Centerline& line, double clearance_m, double step_m = 0.025);

/// Deterministic uniform numbers from a std::mt19937_64 stream (same on every platform).
/// (std::uniform_real_distribution differs between standard libraries.)
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(engine_() >> 11) * 0x1.0p-53);
  }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }
  int integer(int lo, int hi) {  // inclusive
    return lo + static_cast<int>(engine_() % static_cast<std::uint64_t>(hi - lo + 1));
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace auriga::tracks::detail
