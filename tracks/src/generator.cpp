// Procedural closed loops: random straights and turns whose turning sums to 2 pi, closed
// exactly by a least-norm change of the straights' lengths (position is linear in them).
#include "auriga/tracks/generator.hpp"

#include <algorithm>
#include <exception>
#include <cmath>
#include <numbers>
#include <sstream>

#include <Eigen/Dense>

#include "geometry.hpp"

namespace auriga::tracks {

namespace detail {

void append_turn(std::vector<Segment>& out, double radius_m, double angle_rad, double clothoid_m) {
  const double sign = angle_rad >= 0.0 ? 1.0 : -1.0;
  const double k = sign / radius_m;
  const double turn = std::abs(angle_rad);
  // two clothoids 0 -> k -> 0 of length lc turn by lc / R together
  double lc = std::min(clothoid_m, turn * radius_m);
  const double arc = turn * radius_m - lc;
  out.push_back(Segment::clothoid(lc, 0.0, k));
  if (arc > 1e-9) out.push_back(Segment::arc(arc, k));
  out.push_back(Segment::clothoid(lc, k, 0.0));
}

namespace {

double turning_of(const std::vector<Segment>& segs) {
  double t = 0.0;
  for (const Segment& s : segs) t += 0.5 * s.length_m * (s.curvature_start_1pm + s.curvature_end_1pm);
  return t;
}

// end position of the chain with the current straight lengths, and each straight's direction
Eigen::Vector2d chain_end(const std::vector<LoopPiece>& pieces, std::vector<Eigen::Vector2d>* dirs) {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double heading = 0.0;
  if (dirs) dirs->clear();
  for (const LoopPiece& piece : pieces) {
    if (piece.straight) {
      const Eigen::Vector2d d(std::cos(heading), std::sin(heading));
      if (dirs) dirs->push_back(d);
      p += piece.length_m * d;
    } else {
      const Centerline local(Pose2{Eigen::Vector2d::Zero(), heading}, piece.segments, false);
      p += local.end_point().position_m;
      heading += turning_of(piece.segments);
    }
  }
  return p;
}

}  // namespace

bool close_with_straights(std::vector<LoopPiece>& pieces) {
  std::vector<Eigen::Vector2d> dirs;
  for (int iter = 0; iter < 3; ++iter) {
    const Eigen::Vector2d gap = chain_end(pieces, &dirs);
    if (dirs.size() < 2) return false;
    Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
    for (const auto& d : dirs) m += d * d.transpose();
    // the straights must span the plane well
    if (m.determinant() < 1e-3 * m.trace() * m.trace()) return false;
    const Eigen::Vector2d lambda = m.ldlt().solve(-gap);
    std::size_t j = 0;
    for (LoopPiece& piece : pieces) {
      if (piece.straight) piece.length_m += dirs[j++].dot(lambda);
    }
    if (gap.norm() < 1e-13) break;
  }
  return true;
}

std::vector<Segment> flatten_from_mid_first(const std::vector<LoopPiece>& pieces) {
  std::vector<Segment> out;
  const double half = 0.5 * pieces.front().length_m;
  out.push_back(Segment::line(half));
  for (std::size_t i = 1; i < pieces.size(); ++i) {
    const LoopPiece& p = pieces[i];
    if (p.straight) {
      if (p.length_m > 0.0) out.push_back(Segment::line(p.length_m));
    } else {
      out.insert(out.end(), p.segments.begin(), p.segments.end());
    }
  }
  out.push_back(Segment::line(pieces.front().length_m - half));
  return out;
}

bool self_clear(const Centerline& line, double clearance_m, double step_m) {
  const double length = line.length_m();
  const int n = std::max(8, static_cast<int>(std::ceil(length / step_m)));
  const double ds = length / n;
  std::vector<Eigen::Vector2d> pts(static_cast<std::size_t>(n) + (line.closed() ? 0 : 1));
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = line.position_at(static_cast<double>(i) * ds);
  const double kmax = line.max_abs_curvature_1pm();
  // along-curve distance within which a curve of curvature <= kmax cannot get farther than the clearance
  double near_s = 0.0;
  if (kmax > 0.0) {
    const double r = 1.0 / kmax;
    near_s = 2.0 * r * std::asin(std::min(1.0, clearance_m / (2.0 * r)));
  } else {
    near_s = clearance_m;
  }
  near_s += 2.0 * ds;
  const double limit = clearance_m + ds;
  const double limit2 = limit * limit;
  const std::size_t count = pts.size();
  const long skip = static_cast<long>(std::ceil(near_s / ds));
  for (std::size_t i = 0; i < count; ++i) {
    for (std::size_t j = i + static_cast<std::size_t>(skip); j < count; ++j) {
      if (line.closed()) {
        const long back = static_cast<long>(count) - static_cast<long>(j) + static_cast<long>(i);
        if (back < skip) break;  // close to i going the other way round the loop
      }
      if ((pts[i] - pts[j]).squaredNorm() < limit2) return false;
    }
  }
  return true;
}

}  // namespace detail

double driven_lane_reach_m(const LaneLayout& layout) {
  const int mirror = layout.lane_count - 1 - layout.driving_lane;
  return std::max(std::abs(layout.lane_center_offset_m(layout.driving_lane)),
                  std::abs(layout.lane_center_offset_m(mirror)));
}

double effective_min_radius_m(const GeneratorConfig& c) {
  if (!(c.min_lane_radius_m > 0.0)) return c.min_radius_m;
  return std::max(c.min_radius_m, c.min_lane_radius_m + driven_lane_reach_m(c.layout));
}

void validate(const GeneratorConfig& c) {
  auto fail = [](const std::string& field, double value, const std::string& rule) {
    std::ostringstream os;
    os << "generator." << field << " = " << value << ": " << rule;
    throw std::invalid_argument(os.str());
  };
  detail::validate_layout(c.layout, "generator.layout");
  const double hw = c.layout.half_width_m();
  if (!(c.min_radius_m > hw)) {
    std::ostringstream rule;
    rule << "must exceed the road's half width " << hw << " m (the inner edge would fold)";
    fail("min_radius_m", c.min_radius_m, rule.str());
  }
  if (!(c.max_radius_m >= c.min_radius_m)) fail("max_radius_m", c.max_radius_m, "must be >= min_radius_m");
  if (!(c.min_lane_radius_m >= 0.0 && c.min_lane_radius_m <= 1000.0))
    fail("min_lane_radius_m", c.min_lane_radius_m, "must be in [0, 1000]");
  if (effective_min_radius_m(c) > c.max_radius_m) {
    std::ostringstream rule;
    rule << "with the lanes driven " << driven_lane_reach_m(c.layout)
         << " m off the centerline it needs centerline radii >= " << effective_min_radius_m(c)
         << " m, above max_radius_m = " << c.max_radius_m;
    fail("min_lane_radius_m", c.min_lane_radius_m, rule.str());
  }
  if (!(c.max_radius_m <= 1000.0)) fail("max_radius_m", c.max_radius_m, "must be <= 1000");
  if (!(c.min_length_m > 0.0)) fail("min_length_m", c.min_length_m, "must be > 0");
  if (!(c.max_length_m >= c.min_length_m)) fail("max_length_m", c.max_length_m, "must be >= min_length_m");
  if (!(c.max_length_m <= 10000.0)) fail("max_length_m", c.max_length_m, "must be <= 10000");
  if (!(c.min_straight_m > 0.0)) fail("min_straight_m", c.min_straight_m, "must be > 0");
  if (!(c.max_straight_m >= c.min_straight_m)) fail("max_straight_m", c.max_straight_m, "must be >= min_straight_m");
  if (!(c.clothoid_length_m > 0.0)) fail("clothoid_length_m", c.clothoid_length_m, "must be > 0");
  if (!(c.margin_m >= 0.0)) fail("margin_m", c.margin_m, "must be >= 0");
  if (c.max_attempts < 1 || c.max_attempts > 1000000) {
    fail("max_attempts", c.max_attempts, "must be in [1, 1000000]");
  }
}

namespace {

enum class Feature { Turn, Hairpin, SBend };

struct RawTurn {
  double radius_m;
  double angle_rad;  // magnitude
  bool with_loop;    // turns in the loop's direction
  bool scaled;       // scaled so that the turning sums to 2 pi (all but hairpins)
};

}  // namespace

Road place_features(const Road& road, const FeaturePlacement& fp, std::uint64_t seed) {
  const Centerline& cl = road.centerline();
  // free intervals of the straights, each a [begin, end) station range
  std::vector<std::pair<double, double>> free;
  for (std::size_t i = 0; i < cl.segments().size(); ++i) {
    if (cl.segments()[i].kind != SegmentKind::Line) continue;
    const double a = cl.segment_start_m(i) + fp.clearance_m, b = cl.segment_start_m(i + 1) - fp.clearance_m;
    if (b > a) free.emplace_back(a, b);
  }
  // the road's own features keep their stations
  RoadFeatures f = road.features();
  auto take = [&](double a, double b) {
    std::vector<std::pair<double, double>> next;
    for (const auto& [x, y] : free) {
      if (b <= x || a >= y) {
        next.emplace_back(x, y);
        continue;
      }
      if (a - fp.clearance_m > x) next.emplace_back(x, a - fp.clearance_m);
      if (b + fp.clearance_m < y) next.emplace_back(b + fp.clearance_m, y);
    }
    free = std::move(next);
  };
  for (const auto& z : f.parking) take(z.station_m - z.sign.distance_m, z.station_m + z.length_m());
  for (const auto& l : f.stop_lines) take(l.station_m - l.sign.distance_m, l.station_m + l.width_m);
  for (const auto& c : f.crosswalks) take(c.station_m - c.sign.distance_m, c.station_m + c.length_m);
  for (const auto& h : f.highway) take(h.station_m - h.sign.distance_m, h.station_m + h.length_m);
  // its own stream: the loop's shape does not depend on the placement
  detail::Rng rng(seed * 0x9E3779B97F4A7C15ULL + 0x46454154ULL);  // "FEAT"
  // a start where `length` (plus `before` for the sign) fits, uniform over the room there is
  auto place = [&](double before, double length, const std::string& what) {
    double room = 0.0;
    for (const auto& [a, b] : free) room += std::max(0.0, (b - a) - before - length);
    if (!(room > 0.0)) {
      std::ostringstream os;
      os << "generator.features: no straight of the loop has room for " << what << " (" << before + length
         << " m with its sign, plus clearance_m = " << fp.clearance_m
         << " at each end); raise generator.min_straight_m / max_straight_m or place fewer features";
      throw GenerationError(os.str());
    }
    double u = rng.uniform(0.0, room);
    for (const auto& [a, b] : free) {
      const double r = std::max(0.0, (b - a) - before - length);
      if (u <= r && r > 0.0) {
        const double s = a + before + u;
        take(s - before, s + length);
        return s;
      }
      u -= r;
    }
    const auto& [a, b] = free.back();
    const double s = b - length;
    take(s - before, s + length);
    return s;
  };
  for (int i = 0; i < fp.parking_zones; ++i) {
    ParkingZone z;
    z.bay_count = fp.parking_bays;
    z.fill_probability = fp.parking_fill_probability;
    z.fill_seed = rng.integer(0, 1 << 30);
    z.station_m = place(z.sign.distance_m, z.length_m(), "a parking zone of " + std::to_string(z.bay_count) + " bays");
    f.parking.push_back(z);
  }
  for (int i = 0; i < fp.highway_sections; ++i) {
    HighwaySection h;
    h.length_m = fp.highway_length_m;
    h.station_m = place(h.sign.distance_m, h.length_m, "a highway section");
    f.highway.push_back(h);
  }
  for (int i = 0; i < fp.crosswalks; ++i) {
    Crosswalk c;
    c.station_m = place(c.sign.distance_m, c.length_m, "a crosswalk");
    f.crosswalks.push_back(c);
  }
  for (int i = 0; i < fp.stop_lines; ++i) {
    StopLine l;
    l.station_m = place(l.sign.distance_m, l.width_m, "a stop line");
    f.stop_lines.push_back(l);
  }
  // in station order, each list
  auto by_station = [](const auto& a, const auto& b) { return a.station_m < b.station_m; };
  std::stable_sort(f.parking.begin(), f.parking.end(), by_station);
  std::stable_sort(f.highway.begin(), f.highway.end(), by_station);
  std::stable_sort(f.crosswalks.begin(), f.crosswalks.end(), by_station);
  std::stable_sort(f.stop_lines.begin(), f.stop_lines.end(), by_station);
  Road out = road.with_features(std::move(f));
  try {
    validate_features(out.features(), out);
  } catch (const FeatureError& e) {
    throw GenerationError(std::string("generator.features: ") + e.what());
  }
  return out;
}

Road generate(const GeneratorConfig& config, std::uint64_t seed) {
  validate(config);
  detail::Rng rng(seed);
  const double pi = std::numbers::pi;
  const double clearance = 2.0 * config.layout.half_width_m() + config.margin_m;
  // every lane driven (either way round) keeps min_lane_radius_m: the centerline's radii start higher
  const double rmin = effective_min_radius_m(config), rmax = config.max_radius_m;
  // a hairpin brings the road back beside itself: its radius must leave the clearance
  const double hairpin_rmin = std::max(rmin, 0.5 * clearance + 0.05);
  const bool hairpins = hairpin_rmin <= rmax;
  int fail_turning = 0, fail_closure = 0, fail_straights = 0, fail_length = 0, fail_crossing = 0, fail_features = 0;
  std::exception_ptr last_features_error;

  for (int attempt = 0; attempt < config.max_attempts; ++attempt) {
    const double dir = rng.chance(0.5) ? 1.0 : -1.0;
    const double target = rng.uniform(config.min_length_m, config.max_length_m);
    // a random sequence of features, each after a straight (or, sometimes, right after the last)
    std::vector<Feature> features;
    std::vector<bool> straight_before;
    double estimate = 0.0;
    bool have_hairpin = false, have_sbend = false;
    while (estimate < target || features.size() < 3) {
      Feature f = Feature::Turn;
      const double u = rng.uniform(0.0, 1.0);
      if (!have_sbend && features.size() == 1) f = Feature::SBend;
      else if (hairpins && !have_hairpin && features.size() == 2) f = Feature::Hairpin;
      else if (u < 0.25) f = Feature::SBend;
      else if (u < 0.4 && hairpins) f = Feature::Hairpin;
      have_hairpin |= f == Feature::Hairpin;
      have_sbend |= f == Feature::SBend;
      features.push_back(f);
      straight_before.push_back(features.size() == 1 || rng.chance(0.8));
      const double rmid = 0.5 * (rmin + rmax);
      estimate += 0.5 * (config.min_straight_m + config.max_straight_m) +
                  (f == Feature::SBend ? 2.0 * rmid * 1.0 : f == Feature::Hairpin ? hairpin_rmin * pi : rmid * 1.3);
      if (features.size() > 64) break;
    }
    // angles: s-bends and occasional counter-turns go against the loop, the rest are scaled
    std::vector<std::vector<RawTurn>> turns(features.size());
    double with_sum = 0.0, against_sum = 0.0, fixed_sum = 0.0;
    for (std::size_t i = 0; i < features.size(); ++i) {
      switch (features[i]) {
        case Feature::Turn: {
          const bool against = rng.chance(0.15);
          RawTurn t{rng.uniform(rmin, rmax), rng.uniform(0.5, 1.8), !against, !against};
          turns[i].push_back(t);
          break;
        }
        case Feature::Hairpin: {
          RawTurn t{rng.uniform(hairpin_rmin, std::min(rmax, 1.4 * hairpin_rmin)), rng.uniform(2.9, 3.4), true, false};
          turns[i].push_back(t);
          break;
        }
        case Feature::SBend: {
          const double a = rng.uniform(0.5, 1.3);
          const bool first_with = rng.chance(0.5);
          RawTurn first{rng.uniform(rmin, std::min(rmax, 2.0 * rmin + 0.5)), a, first_with, first_with};
          RawTurn second{rng.uniform(rmin, std::min(rmax, 2.0 * rmin + 0.5)), a * rng.uniform(0.8, 1.25),
                         !first_with, !first_with};
          turns[i].push_back(first);
          turns[i].push_back(second);
          break;
        }
      }
      for (const RawTurn& t : turns[i]) {
        if (t.scaled) with_sum += t.angle_rad;
        else if (t.with_loop) fixed_sum += t.angle_rad;
        else against_sum += t.angle_rad;
      }
    }
    // long loops have more turning than one lap needs: turn some against the loop instead
    for (int flips = 0; flips < 64 && with_sum > 1.5 * (2.0 * pi + against_sum - fixed_sum); ++flips) {
      std::vector<RawTurn*> scalable;
      for (auto& group : turns) {
        for (RawTurn& t : group) {
          if (t.scaled && group.size() == 1) scalable.push_back(&t);
        }
      }
      if (scalable.size() < 2) break;
      RawTurn* t = scalable[static_cast<std::size_t>(rng.integer(0, static_cast<int>(scalable.size()) - 1))];
      t->with_loop = false;
      t->scaled = false;
      with_sum -= t->angle_rad;
      against_sum += t->angle_rad;
    }
    const double scale = (2.0 * pi + against_sum - fixed_sum) / with_sum;
    bool ok = scale > 0.4 && scale < 2.5;
    for (auto& group : turns) {
      for (RawTurn& t : group) {
        if (t.scaled) t.angle_rad *= scale;
        if (t.angle_rad < 0.35 || t.angle_rad > 3.7) ok = false;
      }
    }
    if (!ok) {
      ++fail_turning;
      continue;
    }
    std::vector<detail::LoopPiece> pieces;
    for (std::size_t i = 0; i < features.size(); ++i) {
      if (straight_before[i]) {
        pieces.push_back({true, rng.uniform(config.min_straight_m, config.max_straight_m), {}});
      }
      detail::LoopPiece fixed;
      for (const RawTurn& t : turns[i]) {
        detail::append_turn(fixed.segments, t.radius_m, (t.with_loop ? dir : -dir) * t.angle_rad,
                            config.clothoid_length_m);
      }
      pieces.push_back(std::move(fixed));
    }
    if (!detail::close_with_straights(pieces)) {
      ++fail_closure;
      continue;
    }
    bool straights_ok = true;
    for (const auto& p : pieces) {
      if (p.straight && (p.length_m < config.min_straight_m || p.length_m > config.max_straight_m)) {
        straights_ok = false;
      }
    }
    if (!straights_ok) {
      ++fail_straights;
      continue;
    }
    Centerline line(Pose2{}, detail::flatten_from_mid_first(pieces), true);
    if (line.length_m() < config.min_length_m || line.length_m() > config.max_length_m) {
      ++fail_length;
      continue;
    }
    if (line.closure_error_m() > 1e-9) {
      ++fail_closure;
      continue;
    }
    if (!detail::self_clear(line, clearance)) {
      ++fail_crossing;
      continue;
    }
    Road road(std::move(line), config.layout, "seed_" + std::to_string(seed));
    if (config.features == FeaturePlacement{}) return road;
    try {
      return place_features(road, config.features, seed);
    } catch (const GenerationError&) {
      // the straights of this loop cannot hold them: another loop
      ++fail_features;
      last_features_error = std::current_exception();
    }
  }
  std::string features_reason;
  if (last_features_error) {
    try {
      std::rethrow_exception(last_features_error);
    } catch (const GenerationError& e) {
      features_reason = std::string(e.what()) + "; ";
    }
  }
  std::ostringstream os;
  os << features_reason << "generator: seed " << seed << ": no loop met the config in max_attempts = " << config.max_attempts
     << " (rejected: " << fail_turning << " turning, " << fail_closure << " closure, " << fail_straights
     << " straights outside [min_straight_m, max_straight_m], " << fail_length
     << " length outside [min_length_m, max_length_m], " << fail_crossing
     << " self-intersection with margin_m, " << fail_features
     << " straights too short for generator.features); widen the length or straight ranges, or lower min_radius_m or margin_m";
  throw GenerationError(os.str());
}

}  // namespace auriga::tracks
