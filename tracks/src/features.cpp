// Road features: geometry of parking zones, stop lines, crosswalks, highway sections; their
// props, paint and ground-truth queries; validation against the road.
#include "auriga/tracks/features.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "auriga/tracks/road.hpp"
#include "geometry.hpp"

namespace auriga::tracks {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

std::string idx(const char* list, std::size_t i) { return std::string(list) + "[" + std::to_string(i) + "]"; }

// uniform in [0, 1) from 53 bits: the same on every standard library
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// the lateral geometry of a zone's bays: signed offsets from the road centre
struct ZoneLateral {
  double sign = -1.0;   // -1 right, +1 left
  double edge_inner;    // |offset| of the edge marking's inner edge (the lane's side)
  double bay_inner;     // |offset| where the bay starts (the edge marking's outer edge)
  double bay_outer;     // |offset| where the outer line starts
  double line_outer;    // |offset| of the outer line's outer edge
};

ZoneLateral zone_lateral(const Road& road, const ParkingZone& z) {
  const LaneLayout& l = road.layout_at(z.station_m);
  const int e = z.side == RoadSide::Right ? 0 : l.lane_count;
  const Marking mk = l.resolved_markings()[static_cast<std::size_t>(e)];
  ZoneLateral g;
  g.sign = z.side == RoadSide::Right ? -1.0 : 1.0;
  const double o = std::abs(l.marking_offset_m(e));
  g.edge_inner = o - 0.5 * mk.width_m;
  g.bay_inner = o + 0.5 * mk.width_m;
  g.bay_outer = g.bay_inner + z.bay_depth_m;
  g.line_outer = g.bay_outer + z.line_width_m;
  return g;
}

// a signed lateral range from two magnitudes on the zone's side
std::pair<double, double> side_range(const ZoneLateral& g, double a, double b) {
  const double x = g.sign * a, y = g.sign * b;
  return {std::min(x, y), std::max(x, y)};
}

double bay_begin(const ParkingZone& z, int i) { return z.station_m + z.line_width_m + i * (z.bay_length_m + z.line_width_m); }

// the cars of a zone in road coordinates (centre station, lateral, relative yaw), hand-placed
// first, then the random fill
struct CarSpec {
  int bay = 0;
  double station_m = 0.0, lateral_m = 0.0, yaw_rad = 0.0;
  ParkedCar car;
  int source = 0;  // index in cars (hand-placed), -1: random fill
};

std::vector<CarSpec> zone_cars(const Road& road, const ParkingZone& z) {
  const ZoneLateral g = zone_lateral(road, z);
  const double lat_c = g.sign * 0.5 * (g.bay_inner + g.bay_outer);
  std::vector<CarSpec> out;
  std::vector<bool> taken(static_cast<std::size_t>(std::max(0, z.bay_count)), false);
  for (std::size_t k = 0; k < z.cars.size(); ++k) {
    const ParkedCar& c = z.cars[k];
    CarSpec s;
    s.bay = c.bay;
    s.station_m = bay_begin(z, c.bay) + 0.5 * z.bay_length_m + c.offset_long_m;
    s.lateral_m = lat_c + c.offset_lat_m;
    s.yaw_rad = c.yaw_deg * kDeg;
    s.car = c;
    s.source = static_cast<int>(k);
    out.push_back(s);
    if (c.bay >= 0 && c.bay < z.bay_count) taken[static_cast<std::size_t>(c.bay)] = true;
  }
  if (z.fill_probability > 0.0) {
    std::mt19937_64 rng(z.fill_seed);
    for (int b = 0; b < z.bay_count; ++b) {
      // four draws per bay, used or not: one bay's fill never shifts another's
      const double u = uniform01(rng), jl = 2.0 * uniform01(rng) - 1.0, jd = 2.0 * uniform01(rng) - 1.0,
                   jy = 2.0 * uniform01(rng) - 1.0;
      if (taken[static_cast<std::size_t>(b)] || !(u < z.fill_probability)) continue;
      CarSpec s;
      s.bay = b;
      s.car = ParkedCar{};
      s.car.bay = b;
      s.car.offset_long_m = jl * z.fill_long_jitter_m;
      s.car.offset_lat_m = jd * z.fill_lat_jitter_m;
      s.car.yaw_deg = jy * z.fill_yaw_jitter_deg;
      s.station_m = bay_begin(z, b) + 0.5 * z.bay_length_m + s.car.offset_long_m;
      s.lateral_m = lat_c + s.car.offset_lat_m;
      s.yaw_rad = s.car.yaw_deg * kDeg;
      s.source = -1;
      out.push_back(s);
    }
  }
  return out;
}

// a car's footprint corners in road coordinates (station, lateral), counter-clockwise; zones
// lie on straights, so station and lateral are a Cartesian frame there
std::array<Eigen::Vector2d, 4> road_corners(const CarSpec& c) {
  const Eigen::Vector2d ctr(c.station_m, c.lateral_m);
  const Eigen::Vector2d ax(std::cos(c.yaw_rad), std::sin(c.yaw_rad)), ay(-ax.y(), ax.x());
  const double hl = 0.5 * c.car.length_m, hw = 0.5 * c.car.width_m;
  return {ctr - hl * ax - hw * ay, ctr + hl * ax - hw * ay, ctr + hl * ax + hw * ay, ctr - hl * ax + hw * ay};
}

// separating axis test of two convex quadrilaterals
bool quads_overlap(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b) {
  for (const auto* q : {&a, &b}) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d e = (*q)[static_cast<std::size_t>((i + 1) % 4)] - (*q)[static_cast<std::size_t>(i)];
      const Eigen::Vector2d n(-e.y(), e.x());
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& p : a) amin = std::min(amin, n.dot(p)), amax = std::max(amax, n.dot(p));
      for (const auto& p : b) bmin = std::min(bmin, n.dot(p)), bmax = std::max(bmax, n.dot(p));
      if (amax <= bmin || bmax <= amin) return false;
    }
  }
  return true;
}

// the station range of every segment kind other than Line met in [a, b] (wrapping): the
// first curved station, or a negative value when [a, b] is straight
double first_curved_station(const Centerline& cl, double a, double b) {
  const double len = cl.length_m();
  double s = a;
  while (s < b) {
    const double base = cl.closed() ? len * std::floor(s / len) : 0.0;
    const std::size_t i = cl.segment_at(s - base);
    const double seg_end = base + cl.segment_start_m(i + 1);
    if (cl.segments()[i].kind != SegmentKind::Line && seg_end > s + 1e-9) return std::max(s, base + cl.segment_start_m(i));
    s = std::max(seg_end, s + 1e-9);
    if (!cl.closed() && s >= len) break;
  }
  return -1.0;
}

// [a, b) and [c, d) overlap on the road (wrapping on a loop)
bool ranges_overlap(const Centerline& cl, double a, double b, double c, double d) {
  auto ov = [](double a0, double b0, double c0, double d0) { return a0 < d0 && c0 < b0; };
  if (ov(a, b, c, d)) return true;
  if (!cl.closed()) return false;
  const double L = cl.length_m();
  return ov(a + L, b + L, c, d) || ov(a, b, c + L, d + L);
}

// where a feature's sign stands: `before_m` along the road before station s, right of the road
Prop sign_prop(const Road& road, SignType type, double s, const FeatureSign& sign) {
  const Centerline& cl = road.centerline();
  const double st = cl.normalize_station(s - sign.distance_m);
  const double off = -(road.layout_at(st).half_width_m() + sign.offset_m);
  const Eigen::Vector2d p = road.point_at(st, off);
  Prop pr;
  pr.kind = PropKind::Sign;
  pr.sign = type;
  pr.x_m = p.x();
  pr.y_m = p.y();
  pr.yaw_rad = detail::wrap_angle(cl.heading_at(st) + std::numbers::pi);  // facing the oncoming car
  return resolve_prop_sizes(pr);
}

struct Built {
  std::vector<Prop> props;
  std::vector<PlacedCar> cars;
};

Built build(const Road& road) {
  Built out;
  const RoadFeatures& f = road.features();
  const Centerline& cl = road.centerline();
  int id = kFeaturePropIdBase;
  for (std::size_t zi = 0; zi < f.parking.size(); ++zi) {
    const ParkingZone& z = f.parking[zi];
    if (z.sign.enabled) {
      Prop p = sign_prop(road, SignType::Parking, z.station_m, z.sign);
      p.id = id++;
      out.props.push_back(p);
    }
    for (const CarSpec& c : zone_cars(road, z)) {
      const double st = cl.normalize_station(c.station_m);
      PlacedCar pc;
      pc.zone = static_cast<int>(zi);
      pc.bay = c.bay;
      pc.prop_id = id++;
      pc.center_m = road.point_at(st, c.lateral_m);
      pc.yaw_rad = detail::wrap_angle(cl.heading_at(st) + c.yaw_rad);
      pc.length_m = c.car.length_m;
      pc.width_m = c.car.width_m;
      pc.height_m = c.car.height_m;
      pc.color_rgb = c.car.color_rgb;
      const auto rc = road_corners(c);
      pc.extent = {1e300, -1e300, 1e300, -1e300};
      for (std::size_t k = 0; k < 4; ++k) {
        pc.corners_m[k] = road.point_at(cl.normalize_station(rc[k].x()), rc[k].y());
        pc.extent.station_begin_m = std::min(pc.extent.station_begin_m, rc[k].x());
        pc.extent.station_end_m = std::max(pc.extent.station_end_m, rc[k].x());
        pc.extent.lateral_min_m = std::min(pc.extent.lateral_min_m, rc[k].y());
        pc.extent.lateral_max_m = std::max(pc.extent.lateral_max_m, rc[k].y());
      }
      Prop p;
      p.kind = PropKind::Box;
      p.id = pc.prop_id;
      p.x_m = pc.center_m.x();
      p.y_m = pc.center_m.y();
      p.yaw_rad = pc.yaw_rad;
      p.length_m = pc.length_m;
      p.width_m = pc.width_m;
      p.height_m = pc.height_m;
      p.color_rgb = pc.color_rgb;
      out.props.push_back(p);
      out.cars.push_back(pc);
    }
  }
  for (const StopLine& l : f.stop_lines) {
    if (!l.sign.enabled) continue;
    Prop p = sign_prop(road, SignType::Stop, l.station_m, l.sign);
    p.id = id++;
    out.props.push_back(p);
  }
  for (const Crosswalk& c : f.crosswalks) {
    if (!c.sign.enabled) continue;
    Prop p = sign_prop(road, SignType::Crosswalk, c.station_m, c.sign);
    p.id = id++;
    out.props.push_back(p);
  }
  for (const HighwaySection& h : f.highway) {
    if (!h.sign.enabled) continue;
    Prop p = sign_prop(road, SignType::HighwayEntrance, h.station_m, h.sign);
    p.id = id++;
    out.props.push_back(p);
    p = sign_prop(road, SignType::HighwayExit, h.station_m + h.length_m, h.sign);
    p.id = id++;
    out.props.push_back(p);
  }
  return out;
}

std::optional<FeatureAhead> next_of(const Road& road, const std::vector<std::pair<double, double>>& ranges, double s,
                                    double max_ahead) {
  const Centerline& cl = road.centerline();
  const double st = cl.normalize_station(s);
  std::optional<FeatureAhead> best;
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const double a = cl.normalize_station(ranges[i].first);
    double d = a - st;
    if (cl.closed() && d < 0.0) d += cl.length_m();
    if (d < 0.0 || d > max_ahead) continue;
    if (!best || d < best->distance_m) best = FeatureAhead{static_cast<int>(i), a, a + ranges[i].second, d};
  }
  return best;
}

}  // namespace

std::vector<Bay> parking_bays(const Road& road, int zone) {
  const ParkingZone& z = road.features().parking.at(static_cast<std::size_t>(zone));
  const ZoneLateral g = zone_lateral(road, z);
  const auto [lo, hi] = side_range(g, g.bay_inner, g.bay_outer);
  std::vector<Bay> out;
  for (int i = 0; i < z.bay_count; ++i) {
    Bay b;
    b.zone = zone;
    b.index = i;
    b.box = {bay_begin(z, i), bay_begin(z, i) + z.bay_length_m, lo, hi};
    const double sc = road.centerline().normalize_station(b.box.station_begin_m + 0.5 * z.bay_length_m);
    b.center_m = road.point_at(sc, 0.5 * (lo + hi));
    b.heading_rad = road.centerline().heading_at(sc);
    out.push_back(b);
  }
  return out;
}

std::vector<PlacedCar> parked_cars(const Road& road) { return build(road).cars; }
std::vector<Prop> feature_props(const Road& road) { return build(road).props; }

std::vector<FeaturePaint> feature_paint(const Road& road) {
  std::vector<FeaturePaint> out;
  const RoadFeatures& f = road.features();
  for (std::size_t zi = 0; zi < f.parking.size(); ++zi) {
    const ParkingZone& z = f.parking[zi];
    const ZoneLateral g = zone_lateral(road, z);
    const int fi = static_cast<int>(zi);
    // the outer line, then the end lines from the edge marking to the outer line's outer edge
    const auto [olo, ohi] = side_range(g, g.bay_outer, g.line_outer);
    out.push_back({FeatureKind::ParkingLine, fi, {z.station_m, z.station_m + z.length_m(), olo, ohi}});
    const auto [elo, ehi] = side_range(g, g.bay_inner, g.bay_outer);
    for (int k = 0; k <= z.bay_count; ++k) {
      const double a = z.station_m + k * (z.bay_length_m + z.line_width_m);
      out.push_back({FeatureKind::ParkingLine, fi, {a, a + z.line_width_m, elo, ehi}});
    }
  }
  for (std::size_t i = 0; i < f.stop_lines.size(); ++i) {
    const StopLine& l = f.stop_lines[i];
    const LaneLayout& lay = road.layout_at(l.station_m);
    const int j = l.lane < 0 ? lay.driving_lane : l.lane;
    // between the inner edges of the lane's markings: paint meets paint edge to edge
    const auto marks = lay.resolved_markings();
    out.push_back({FeatureKind::StopLine, static_cast<int>(i),
                   {l.station_m, l.station_m + l.width_m,
                    lay.marking_offset_m(j) + 0.5 * marks[static_cast<std::size_t>(j)].width_m,
                    lay.marking_offset_m(j + 1) - 0.5 * marks[static_cast<std::size_t>(j) + 1].width_m}});
  }
  for (std::size_t i = 0; i < f.crosswalks.size(); ++i) {
    const Crosswalk& c = f.crosswalks[i];
    const LaneLayout& lay = road.layout_at(c.station_m);
    const int j0 = c.span == CrosswalkSpan::AllLanes ? 0 : lay.driving_lane;
    const int j1 = c.span == CrosswalkSpan::AllLanes ? lay.lane_count - 1 : lay.driving_lane;
    for (int j = j0; j <= j1; ++j) {
      const auto marks = lay.resolved_markings();
      const double inner = lay.marking_offset_m(j + 1) - lay.marking_offset_m(j) -
                           0.5 * (marks[static_cast<std::size_t>(j)].width_m + marks[static_cast<std::size_t>(j) + 1].width_m);
      const double period = c.stripe_width_m + c.gap_m;
      const int n = std::max(1, static_cast<int>(std::floor((inner + c.gap_m) / period + 1e-9)));
      const double total = n * c.stripe_width_m + (n - 1) * c.gap_m;
      const double first = lay.lane_center_offset_m(j) - 0.5 * total;
      for (int k = 0; k < n; ++k) {
        const double lo = first + k * period;
        out.push_back({FeatureKind::Crosswalk, static_cast<int>(i),
                       {c.station_m, c.station_m + c.length_m, lo, lo + c.stripe_width_m}});
      }
    }
  }
  return out;
}

std::vector<StationBox> feature_mat(const Road& road, double margin_m) {
  std::vector<StationBox> out;
  for (const ParkingZone& z : road.features().parking) {
    const ZoneLateral g = zone_lateral(road, z);
    const double hw = road.layout_at(z.station_m).half_width_m();
    const auto [lo, hi] = side_range(g, hw, g.line_outer + margin_m);
    out.push_back({z.station_m - margin_m, z.station_m + z.length_m() + margin_m, lo, hi});
  }
  return out;
}

std::optional<FeatureAhead> next_stop_line(const Road& road, double s, double max_ahead_m) {
  std::vector<std::pair<double, double>> r;
  for (const auto& l : road.features().stop_lines) r.emplace_back(l.station_m, l.width_m);
  return next_of(road, r, s, max_ahead_m);
}
std::optional<FeatureAhead> next_crosswalk(const Road& road, double s, double max_ahead_m) {
  std::vector<std::pair<double, double>> r;
  for (const auto& c : road.features().crosswalks) r.emplace_back(c.station_m, c.length_m);
  return next_of(road, r, s, max_ahead_m);
}
std::optional<FeatureAhead> next_parking_zone(const Road& road, double s, double max_ahead_m) {
  std::vector<std::pair<double, double>> r;
  for (const auto& z : road.features().parking) r.emplace_back(z.station_m, z.length_m());
  return next_of(road, r, s, max_ahead_m);
}
std::optional<FeatureAhead> next_highway_section(const Road& road, double s, double max_ahead_m) {
  std::vector<std::pair<double, double>> r;
  for (const auto& h : road.features().highway) r.emplace_back(h.station_m, h.length_m);
  return next_of(road, r, s, max_ahead_m);
}
bool in_highway(const Road& road, double s) { return &road.layout_at(s) != &road.layout(); }

void validate_features(const RoadFeatures& f, const Road& road) {
  const Centerline& cl = road.centerline();
  const double L = cl.length_m();
  // a feature's station range on the road: starts on it, and on an open road ends on it
  auto on_road = [&](const std::string& key, double a, double len, const char* what) {
    if (!(a < L))
      throw FeatureError(key + ".station_m", key + ".station_m = " + num(a) + ": must be below the road's length " +
                                                 num(L) + " m");
    if (!cl.closed() && a + len > L + 1e-9)
      throw FeatureError(key + ".station_m", key + ".station_m = " + num(a) + ": the " + what + " (" + num(len) +
                                                 " m) runs past the road's end at " + num(L) + " m");
  };
  auto sign_on_road = [&](const std::string& key, double s, const FeatureSign& sign) {
    if (sign.enabled && !cl.closed() && s - sign.distance_m < 0.0)
      throw FeatureError(key + ".sign.distance_m", key + ".sign.distance_m = " + num(sign.distance_m) +
                                                       ": the sign would stand before the road's start (station " +
                                                       num(s - sign.distance_m) + " m)");
  };
  struct Range {
    std::string key;
    double a, b;
  };
  std::vector<Range> ranges;  // painted features: must not overlap each other
  for (std::size_t zi = 0; zi < f.parking.size(); ++zi) {
    const ParkingZone& z = f.parking[zi];
    const std::string key = idx("parking", zi);
    on_road(key, z.station_m, z.length_m(), "zone");
    sign_on_road(key, z.station_m, z.sign);
    if (const double c = first_curved_station(cl, z.station_m, z.station_m + z.length_m()); c >= 0.0)
      throw FeatureError(key + ".station_m", key + ".station_m = " + num(z.station_m) + ": the zone (to station " +
                                                 num(z.station_m + z.length_m()) + " m) overlaps the curve at station " +
                                                 num(cl.normalize_station(c)) + " m: a zone must lie on a straight");
    for (const HighwaySection& h : f.highway)
      if (ranges_overlap(cl, z.station_m, z.station_m + z.length_m(), h.station_m, h.station_m + h.length_m))
        throw FeatureError(key + ".station_m", key + ".station_m = " + num(z.station_m) +
                                                   ": the zone overlaps a highway section (not supported)");
    const ZoneLateral g = zone_lateral(road, z);
    // the bays must not reach another part of the road: every point of the outer line projects
    // back onto the zone itself (another part's centerline would be nearer otherwise)
    for (double s = z.station_m; s <= z.station_m + z.length_m() + 1e-9; s += 0.05) {
      const double st = cl.normalize_station(s);
      const Frenet fr = road.project(road.point_at(st, g.sign * g.line_outer));
      double d = std::abs(fr.station_m - st);
      if (cl.closed()) d = std::min(d, L - d);
      if (d > 0.01)
        throw FeatureError(key + ".station_m", key + ".station_m = " + num(z.station_m) +
                                                   ": the zone's outer line at station " + num(st) +
                                                   " m runs onto the road near station " + num(fr.station_m) + " m");
    }
    std::vector<CarSpec> cars = zone_cars(road, z);
    for (std::size_t k = 0; k < cars.size(); ++k) {
      const CarSpec& c = cars[k];
      const std::string ck = c.source >= 0 ? key + ".cars[" + std::to_string(c.source) + "]"
                                           : key + " (random fill, bay " + std::to_string(c.bay) + ")";
      const std::string ckey = c.source >= 0 ? ck : key + ".fill_probability";
      if (c.bay < 0 || c.bay >= z.bay_count)
        throw FeatureError(ck + ".bay", ck + ".bay = " + std::to_string(c.bay) + ": must be below bay_count " +
                                            std::to_string(z.bay_count));
      if (z.bay_depth_m < c.car.width_m)
        throw FeatureError(key + ".bay_depth_m", key + ".bay_depth_m = " + num(z.bay_depth_m) +
                                                     ": the bay is narrower than the car " + ck + " (" +
                                                     num(c.car.width_m) + " m wide)");
      if (z.bay_length_m < c.car.length_m)
        throw FeatureError(key + ".bay_length_m", key + ".bay_length_m = " + num(z.bay_length_m) +
                                                      ": the bay is shorter than the car " + ck + " (" +
                                                      num(c.car.length_m) + " m long)");
      const auto q = road_corners(c);
      for (const auto& p : q) {
        if (g.sign * p.y() < g.edge_inner - 1e-9)
          throw FeatureError(ckey, ck + ": the car reaches into the lane (a corner " +
                                       num(g.edge_inner - g.sign * p.y()) + " m inside the edge marking)");
        if (p.x() < z.station_m - 1e-9 || p.x() > z.station_m + z.length_m() + 1e-9)
          throw FeatureError(ckey, ck + ": the car sticks out of the zone (stations " + num(z.station_m) + " .. " +
                                       num(z.station_m + z.length_m()) + " m)");
      }
      for (std::size_t m = 0; m < k; ++m) {
        if (quads_overlap(q, road_corners(cars[m]))) {
          const std::string other = cars[m].source >= 0 ? key + ".cars[" + std::to_string(cars[m].source) + "]"
                                                        : key + " (random fill, bay " + std::to_string(cars[m].bay) + ")";
          throw FeatureError(ckey, ck + ": overlaps the parked car " + other);
        }
      }
    }
    ranges.push_back({key, z.station_m, z.station_m + z.length_m()});
  }
  for (std::size_t i = 0; i < f.stop_lines.size(); ++i) {
    const StopLine& l = f.stop_lines[i];
    const std::string key = idx("stop_lines", i);
    on_road(key, l.station_m, l.width_m, "line");
    sign_on_road(key, l.station_m, l.sign);
    const LaneLayout& lay = road.layout_at(l.station_m);
    if (l.lane >= lay.lane_count)
      throw FeatureError(key + ".lane", key + ".lane = " + std::to_string(l.lane) + ": the road has " +
                                            std::to_string(lay.lane_count) + " lanes");
    ranges.push_back({key, l.station_m, l.station_m + l.width_m});
  }
  for (std::size_t i = 0; i < f.crosswalks.size(); ++i) {
    const Crosswalk& c = f.crosswalks[i];
    const std::string key = idx("crosswalks", i);
    on_road(key, c.station_m, c.length_m, "crosswalk");
    sign_on_road(key, c.station_m, c.sign);
    ranges.push_back({key, c.station_m, c.station_m + c.length_m});
  }
  for (std::size_t i = 0; i < ranges.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (ranges_overlap(cl, ranges[i].a, ranges[i].b, ranges[j].a, ranges[j].b))
        throw FeatureError(ranges[i].key + ".station_m",
                           ranges[i].key + ": stations " + num(ranges[i].a) + " .. " + num(ranges[i].b) +
                               " m overlap " + ranges[j].key + " (" + num(ranges[j].a) + " .. " + num(ranges[j].b) +
                               " m)");
  for (std::size_t i = 0; i < f.highway.size(); ++i) {
    const HighwaySection& h = f.highway[i];
    const std::string key = idx("highway", i);
    on_road(key, h.station_m, h.length_m, "section");
    sign_on_road(key, h.station_m, h.sign);
    if (cl.closed() && h.length_m >= L)
      throw FeatureError(key + ".length_m", key + ".length_m = " + num(h.length_m) +
                                                ": must be shorter than the loop (" + num(L) + " m)");
    for (std::size_t j = 0; j < i; ++j)
      if (ranges_overlap(cl, h.station_m, h.station_m + h.length_m, f.highway[j].station_m,
                         f.highway[j].station_m + f.highway[j].length_m))
        throw FeatureError(key + ".station_m", key + ": overlaps " + idx("highway", j));
  }
}

}  // namespace auriga::tracks
