// Lane layout, exact projection (closed forms on lines and arcs, safeguarded Newton on
// clothoids), a grid index for hint-less queries, and marking sampling.
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "auriga/tracks/road.hpp"
#include "geometry.hpp"

namespace auriga::tracks {

// ---------------------------------------------------------------------------------------
// lane layout

LaneLayout LaneLayout::bfmc(int lane_count) {
  LaneLayout l;
  l.lane_count = lane_count;
  l.lane_width_m = 0.35;
  l.driving_lane = 0;
  for (int i = 0; i <= lane_count; ++i) {
    const bool edge = i == 0 || i == lane_count;
    l.markings.push_back(Marking{edge ? MarkingStyle::Solid : MarkingStyle::Dashed, 0.02, 0.045, 0.045});
  }
  return l;
}

LaneLayout LaneLayout::highway(int lane_count) {
  LaneLayout l;
  l.lane_count = lane_count;
  l.lane_width_m = 0.37;
  l.driving_lane = 0;
  for (int i = 0; i <= lane_count; ++i) {
    const bool edge = i == 0 || i == lane_count;
    l.markings.push_back(Marking{edge ? MarkingStyle::Solid : MarkingStyle::Dashed, 0.04, 0.09, 0.09});
  }
  return l;
}

std::vector<Marking> LaneLayout::resolved_markings() const {
  if (!markings.empty()) return markings;
  return bfmc(lane_count).markings;
}

namespace {

// centre offsets of every marking: centres spaced lane width + half of both marking widths
std::vector<double> marking_offsets(const LaneLayout& l) {
  const std::vector<Marking> m = l.resolved_markings();
  std::vector<double> off(m.size(), 0.0);
  for (std::size_t i = 1; i < m.size(); ++i) {
    off[i] = off[i - 1] + l.lane_width_m + 0.5 * (m[i - 1].width_m + m[i].width_m);
  }
  const double mid = 0.5 * off.back();
  for (double& o : off) o -= mid;
  return off;
}

}  // namespace

double LaneLayout::marking_offset_m(int i) const {
  assert(i >= 0 && i <= lane_count);
  return marking_offsets(*this)[static_cast<std::size_t>(i)];
}

double LaneLayout::lane_center_offset_m(int j) const {
  assert(j >= 0 && j < lane_count);
  const std::vector<Marking> m = resolved_markings();
  const std::vector<double> off = marking_offsets(*this);
  const auto a = static_cast<std::size_t>(j), b = a + 1;
  return 0.5 * ((off[a] + 0.5 * m[a].width_m) + (off[b] - 0.5 * m[b].width_m));
}

double LaneLayout::half_width_m() const {
  const std::vector<Marking> m = resolved_markings();
  const std::vector<double> off = marking_offsets(*this);
  return std::max(-(off.front() - 0.5 * m.front().width_m), off.back() + 0.5 * m.back().width_m);
}

namespace detail {

void validate_marking(const Marking& m, const std::string& path) {
  auto fail = [&](const std::string& field, double v, const std::string& rule) {
    std::ostringstream os;
    os << path << "." << field << " = " << v << ": " << rule;
    throw std::invalid_argument(os.str());
  };
  if (!(m.width_m > 0.0 && m.width_m <= 0.5)) fail("width_m", m.width_m, "must be in (0, 0.5]");
  if (!(m.dash_on_m > 0.0 && m.dash_on_m <= 100.0)) fail("dash_on_m", m.dash_on_m, "must be in (0, 100]");
  if (!(m.dash_off_m > 0.0 && m.dash_off_m <= 100.0)) fail("dash_off_m", m.dash_off_m, "must be in (0, 100]");
  const int style = static_cast<int>(m.style);
  if (style < 0 || style > 2) fail("style", style, "must be solid, dashed or none");
}

void validate_layout(const LaneLayout& l, const std::string& path) {
  auto fail = [&](const std::string& field, double v, const std::string& rule) {
    std::ostringstream os;
    os << path << "." << field << " = " << v << ": " << rule;
    throw std::invalid_argument(os.str());
  };
  if (l.lane_count < 1 || l.lane_count > 6) fail("lane_count", l.lane_count, "must be in [1, 6]");
  if (!(l.lane_width_m > 0.0 && l.lane_width_m <= 5.0)) fail("lane_width_m", l.lane_width_m, "must be in (0, 5]");
  if (l.driving_lane < 0 || l.driving_lane >= l.lane_count) {
    fail("driving_lane", l.driving_lane, "must be in [0, lane_count - 1]");
  }
  if (!l.markings.empty() && static_cast<int>(l.markings.size()) != l.lane_count + 1) {
    std::ostringstream os;
    os << path << ".markings: has " << l.markings.size() << " entries: must be empty (BFMC default) or lane_count + 1 = "
       << l.lane_count + 1;
    throw std::invalid_argument(os.str());
  }
  for (std::size_t i = 0; i < l.markings.size(); ++i) {
    validate_marking(l.markings[i], path + ".markings[" + std::to_string(i) + "]");
  }
}

}  // namespace detail

void validate(const Marking& marking) { detail::validate_marking(marking, "marking"); }
void validate(const LaneLayout& layout) { detail::validate_layout(layout, "layout"); }

// ---------------------------------------------------------------------------------------
// projection

namespace {

struct Box {
  Eigen::Vector2d lo, hi;
  double distance2(const Eigen::Vector2d& q) const {
    const double dx = std::max({lo.x() - q.x(), 0.0, q.x() - hi.x()});
    const double dy = std::max({lo.y() - q.y(), 0.0, q.y() - hi.y()});
    return dx * dx + dy * dy;
  }
  double distance2(const Box& o) const {
    const double dx = std::max({lo.x() - o.hi.x(), 0.0, o.lo.x() - hi.x()});
    const double dy = std::max({lo.y() - o.hi.y(), 0.0, o.lo.y() - hi.y()});
    return dx * dx + dy * dy;
  }
};

struct LocalMin {
  double u = 0.0;
  double dist2 = std::numeric_limits<double>::infinity();
  bool at_begin = false;  // clamped to the interval's start
  bool at_end = false;    // clamped to the interval's end
};

// closest point of segment i restricted to [a, b], starting Newton at u0
LocalMin local_min(const Centerline& cl, std::size_t i, double a, double b, const Eigen::Vector2d& q, double u0) {
  const Segment& seg = cl.segments()[i];
  LocalMin r;
  auto finish = [&](double u) {
    r.u = std::clamp(u, a, b);
    r.at_begin = r.u <= a;
    r.at_end = r.u >= b;
    r.dist2 = (cl.evaluate(i, r.u).position_m - q).squaredNorm();
    return r;
  };
  const double k = seg.curvature_start_1pm;
  if (seg.kind == SegmentKind::Line || (seg.kind == SegmentKind::Arc && k == 0.0) ||
      (seg.kind == SegmentKind::Clothoid && k == 0.0 && seg.curvature_end_1pm == 0.0)) {
    const CurvePoint p0 = cl.evaluate(i, 0.0);
    const Eigen::Vector2d t(std::cos(p0.heading_rad), std::sin(p0.heading_rad));
    return finish(t.dot(q - p0.position_m));
  }
  if (seg.kind == SegmentKind::Arc) {
    const CurvePoint p0 = cl.evaluate(i, 0.0);
    const Eigen::Vector2d n(-std::sin(p0.heading_rad), std::cos(p0.heading_rad));
    const Eigen::Vector2d centre = p0.position_m + n / k;
    const Eigen::Vector2d v0 = p0.position_m - centre, vq = q - centre;
    if (vq.squaredNorm() == 0.0) return finish(a);
    double phi = std::atan2(v0.x() * vq.y() - v0.y() * vq.x(), v0.dot(vq));
    // phi measured in the arc's direction of travel, in [0, 2 pi)
    if (k < 0.0) phi = -phi;
    if (phi < 0.0) phi += 2.0 * std::numbers::pi;
    const double u = phi / std::abs(k);
    if (u >= a && u <= b) return finish(u);
    // outside the arc: the nearer end (distance grows monotonically away from u on the circle)
    const double da = (cl.evaluate(i, a).position_m - q).squaredNorm();
    const double db = (cl.evaluate(i, b).position_m - q).squaredNorm();
    return finish(da <= db ? a : b);
  }
  // clothoid: f(u) = (p(u) - q) . t(u) is the derivative of half the squared distance
  auto f_of = [&](double u, double* df) {
    const CurvePoint p = cl.evaluate(i, u);
    const Eigen::Vector2d t(std::cos(p.heading_rad), std::sin(p.heading_rad));
    const Eigen::Vector2d n(-t.y(), t.x());
    const Eigen::Vector2d d = p.position_m - q;
    if (df) *df = 1.0 + p.curvature_1pm * d.dot(n);
    return d.dot(t);
  };
  const double fa = f_of(a, nullptr);
  const double fb = f_of(b, nullptr);
  if (fa >= 0.0) {
    // distance grows from a; b may be another local minimum (far points only)
    if (fb <= 0.0) {
      const double da = (cl.evaluate(i, a).position_m - q).squaredNorm();
      const double db = (cl.evaluate(i, b).position_m - q).squaredNorm();
      return finish(da <= db ? a : b);
    }
    return finish(a);
  }
  if (fb <= 0.0) return finish(b);
  double lo = a, hi = b;
  double u = std::clamp(u0, a, b);
  if (u <= a || u >= b) u = 0.5 * (a + b);
  for (int it = 0; it < 60; ++it) {
    double df = 0.0;
    const double fu = f_of(u, &df);
    if (fu < 0.0) lo = u;
    else hi = u;
    double next = (df > 1e-6) ? u - fu / df : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::abs(next - u);
    u = next;
    if (step < 1e-13 || hi - lo < 1e-13) break;
  }
  return finish(u);
}

}  // namespace

struct Road::Index {
  struct Piece {
    std::size_t segment;
    double u0, u1;
    Box box;
    Eigen::Vector2d mid = Eigen::Vector2d::Zero();
  };
  std::vector<Piece> pieces;
  Eigen::Vector2d origin;
  double cell = 0.25;
  int nx = 0, ny = 0;
  std::vector<std::uint32_t> cell_begin;  // nx * ny + 1
  std::vector<std::uint32_t> candidates;  // piece ids sorted by distance to the cell
  double trust_m = 0.0;  // a local minimum closer than this is the global one (within the reach)
};

Road::Road(Centerline centerline, LaneLayout layout, std::string name, RoadFeatures features)
    : centerline_(std::move(centerline)), layout_(std::move(layout)), features_(std::move(features)),
      name_(std::move(name)) {
  if (!centerline_.segments().empty()) index_ = build_index(centerline_);
  if (layout_.driving_lane >= 0 && layout_.driving_lane < layout_.lane_count) {
    lane_offset_m_ = layout_.lane_center_offset_m(layout_.driving_lane);
  }
  highway_layout_ = LaneLayout::highway(layout_.lane_count);
  highway_layout_.driving_lane = layout_.driving_lane;
  if (layout_.driving_lane >= 0 && layout_.driving_lane < layout_.lane_count)
    highway_lane_offset_m_ = highway_layout_.lane_center_offset_m(layout_.driving_lane);
  for (const HighwaySection& h : features_.highway) highway_ranges_.emplace_back(h.station_m, h.station_m + h.length_m);
}

Road Road::with_features(RoadFeatures features) const {
  Road r = *this;
  r.features_ = std::move(features);
  r.highway_ranges_.clear();
  for (const HighwaySection& h : r.features_.highway) r.highway_ranges_.emplace_back(h.station_m, h.station_m + h.length_m);
  return r;
}

namespace {
// whether station s lies in [a, b) on the road (b may exceed the length on a loop)
bool in_range(const Centerline& cl, double s, double a, double b) {
  if (s >= a && s < b) return true;
  return cl.closed() && s + cl.length_m() >= a && s + cl.length_m() < b;
}
}  // namespace

const LaneLayout& Road::layout_at(double s) const {
  if (highway_ranges_.empty()) return layout_;
  const double st = centerline_.normalize_station(s);
  for (const auto& [a, b] : highway_ranges_)
    if (in_range(centerline_, st, a, b)) return highway_layout_;
  return layout_;
}

double Road::lane_offset_at(double s) const {
  if (highway_ranges_.empty()) return lane_offset_m_;
  return &layout_at(s) == &highway_layout_ ? highway_lane_offset_m_ : lane_offset_m_;
}

std::shared_ptr<const Road::Index> Road::build_index(const Centerline& cl) {
  auto index = std::make_shared<Road::Index>();
  const auto& segs = cl.segments();
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const Segment& seg = segs[i];
    const double kmax = std::max(std::abs(seg.curvature_start_1pm), std::abs(seg.curvature_end_1pm));
    const int n = std::max(1, static_cast<int>(std::ceil(std::max(seg.length_m / 0.25, kmax * seg.length_m / 0.25))));
    for (int j = 0; j < n; ++j) {
      Road::Index::Piece p;
      p.segment = i;
      p.u0 = seg.length_m * j / n;
      p.u1 = (j + 1 == n) ? seg.length_m : seg.length_m * (j + 1) / n;
      const double len = p.u1 - p.u0;
      Box box{Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()),
              Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity())};
      for (int k = 0; k <= 4; ++k) {
        const Eigen::Vector2d x = cl.evaluate(i, p.u0 + len * k / 4.0).position_m;
        box.lo = box.lo.cwiseMin(x);
        box.hi = box.hi.cwiseMax(x);
        if (k == 2) p.mid = x;
      }
      // the curve between samples a quarter piece apart deviates less than len/4 * turn/4
      const double pad = 0.25 * len * (kmax * len) * 0.25 + 1e-9;
      box.lo.array() -= pad;
      box.hi.array() += pad;
      p.box = box;
      index->pieces.push_back(p);
    }
  }
  Box all{Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()),
          Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity())};
  for (const auto& p : index->pieces) {
    all.lo = all.lo.cwiseMin(p.box.lo);
    all.hi = all.hi.cwiseMax(p.box.hi);
  }
  const double pad = 2.0;
  all.lo.array() -= pad;
  all.hi.array() += pad;
  const Eigen::Vector2d size = all.hi - all.lo;
  // cells of 0.25 m, coarser for very large maps (at most ~40000 cells)
  index->cell = std::max(0.25, std::sqrt(size.x() * size.y() / 40000.0));
  index->origin = all.lo;
  index->nx = std::max(1, static_cast<int>(std::ceil(size.x() / index->cell)));
  index->ny = std::max(1, static_cast<int>(std::ceil(size.y() / index->cell)));
  const std::size_t np = index->pieces.size();
  std::vector<std::pair<double, std::uint32_t>> scratch;
  index->cell_begin.reserve(static_cast<std::size_t>(index->nx) * index->ny + 1);
  for (int cy = 0; cy < index->ny; ++cy) {
    for (int cx = 0; cx < index->nx; ++cx) {
      index->cell_begin.push_back(static_cast<std::uint32_t>(index->candidates.size()));
      Box c{index->origin + index->cell * Eigen::Vector2d(cx, cy),
            index->origin + index->cell * Eigen::Vector2d(cx + 1, cy + 1)};
      // any point of the cell is within `upper` of some piece's midpoint
      double upper2 = std::numeric_limits<double>::infinity();
      for (const auto& p : index->pieces) {
        const double dx = std::max(std::abs(p.mid.x() - c.lo.x()), std::abs(p.mid.x() - c.hi.x()));
        const double dy = std::max(std::abs(p.mid.y() - c.lo.y()), std::abs(p.mid.y() - c.hi.y()));
        upper2 = std::min(upper2, dx * dx + dy * dy);
      }
      scratch.clear();
      for (std::size_t k = 0; k < np; ++k) {
        const double d2 = c.distance2(index->pieces[k].box);
        if (d2 <= upper2) scratch.emplace_back(d2, static_cast<std::uint32_t>(k));
      }
      std::sort(scratch.begin(), scratch.end());
      for (const auto& s : scratch) index->candidates.push_back(s.second);
    }
  }
  index->cell_begin.push_back(static_cast<std::uint32_t>(index->candidates.size()));

  // trust radius: min(smallest radius, half the distance between parts far apart along the road)
  const double kmax = cl.max_abs_curvature_1pm();
  const double rmin = kmax > 0.0 ? 1.0 / kmax : 1e3;
  const double far_s = std::numbers::pi * std::min(rmin, 1e3) + 0.5;
  double sep2 = std::numeric_limits<double>::infinity();
  std::vector<double> centre_s(np);
  for (std::size_t k = 0; k < np; ++k) {
    const auto& p = index->pieces[k];
    centre_s[k] = cl.segment_start_m(p.segment) + 0.5 * (p.u0 + p.u1);
  }
  const double length = cl.length_m();
  for (std::size_t a = 0; a < np; ++a) {
    for (std::size_t b = a + 1; b < np; ++b) {
      double ds = std::abs(centre_s[b] - centre_s[a]);
      if (cl.closed()) ds = std::min(ds, length - ds);
      if (ds < far_s) continue;
      sep2 = std::min(sep2, index->pieces[a].box.distance2(index->pieces[b].box));
    }
  }
  index->trust_m = 0.9 * std::min({rmin, 0.5 * std::sqrt(sep2), 1e3});
  return index;
}

Frenet Road::project(const Eigen::Vector2d& q, std::optional<double> hint_station_m) const {
  Frenet out;
  const Centerline& cl = centerline_;
  const auto& segs = cl.segments();
  if (segs.empty() || !index_) return out;
  const std::size_t nseg = segs.size();
  const bool closed = cl.closed();
  std::size_t best_i = 0;
  LocalMin best;

  if (hint_station_m && std::isfinite(*hint_station_m)) {
    const double s = cl.normalize_station(*hint_station_m);
    std::size_t i = cl.segment_at(s);
    LocalMin r = local_min(cl, i, 0.0, segs[i].length_m, q, s - cl.segment_start_m(i));
    // walk to neighbours while the minimum sits on a segment boundary
    int dir = 0;
    for (std::size_t step = 0; step < nseg; ++step) {
      if (r.at_end && dir >= 0 && (closed || i + 1 < nseg)) {
        const std::size_t j = (i + 1) % nseg;
        const LocalMin r2 = local_min(cl, j, 0.0, segs[j].length_m, q, 0.0);
        if (r2.at_begin) break;
        i = j;
        r = r2;
        dir = 1;
      } else if (r.at_begin && dir <= 0 && (closed || i > 0)) {
        const std::size_t j = (i + nseg - 1) % nseg;
        const LocalMin r2 = local_min(cl, j, 0.0, segs[j].length_m, q, segs[j].length_m);
        if (r2.at_end) break;
        i = j;
        r = r2;
        dir = -1;
      } else {
        break;
      }
    }
    best_i = i;
    best = r;
  }
  const double trust = index_->trust_m;
  if (!(best.dist2 < trust * trust)) {
    // global search: candidate pieces of the query's cell, nearest boxes first
    const Index& ix = *index_;
    const int cx = static_cast<int>(std::floor((q.x() - ix.origin.x()) / ix.cell));
    const int cy = static_cast<int>(std::floor((q.y() - ix.origin.y()) / ix.cell));
    auto try_piece = [&](const Index::Piece& p) {
      if (p.box.distance2(q) >= best.dist2) return;
      const LocalMin r = local_min(cl, p.segment, p.u0, p.u1, q, 0.5 * (p.u0 + p.u1));
      if (r.dist2 < best.dist2) {
        best = r;
        best_i = p.segment;
      }
    };
    if (cx >= 0 && cy >= 0 && cx < ix.nx && cy < ix.ny) {
      const std::size_t c = static_cast<std::size_t>(cy) * ix.nx + cx;
      for (std::uint32_t k = ix.cell_begin[c]; k < ix.cell_begin[c + 1]; ++k) try_piece(ix.pieces[ix.candidates[k]]);
    } else {
      for (const auto& p : ix.pieces) try_piece(p);
    }
  }
  const CurvePoint p = cl.evaluate(best_i, best.u);
  const Eigen::Vector2d n(-std::sin(p.heading_rad), std::cos(p.heading_rad));
  double station = cl.segment_start_m(best_i) + best.u;
  if (closed && station >= cl.length_m()) station -= cl.length_m();
  out.station_m = station;
  out.road_lateral_m = n.dot(q - p.position_m);
  out.lateral_m = out.road_lateral_m - (highway_ranges_.empty() ? lane_offset_m_ : lane_offset_at(station));
  out.heading_rad = detail::wrap_angle(p.heading_rad);
  out.curvature_1pm = p.curvature_1pm;
  out.segment = best_i;
  return out;
}

// ---------------------------------------------------------------------------------------
// sampling

Eigen::Vector2d Road::point_at(double s, double road_lateral_m) const {
  const Pose2 p = centerline_.pose_at(s);
  return p.position_m + road_lateral_m * Eigen::Vector2d(-std::sin(p.heading_rad), std::cos(p.heading_rad));
}

Pose2 Road::lane_pose_at(double s) const {
  const Pose2 p = centerline_.pose_at(s);
  const double d = lane_offset_at(s);
  return {p.position_m + d * Eigen::Vector2d(-std::sin(p.heading_rad), std::cos(p.heading_rad)), p.heading_rad};
}

namespace {

// stations in [s0, s1] (unwrapped on a loop) fine enough for offsets up to |d| <= dmax, with
// every segment boundary included
std::vector<double> sample_stations(const Centerline& cl, double s0, double s1, double tol, double dmax) {
  std::vector<double> out;
  const double length = cl.length_m();
  if (!cl.closed()) {
    s0 = std::clamp(s0, 0.0, length);
    s1 = std::clamp(s1, 0.0, length);
  }
  out.push_back(s0);
  if (!(s1 > s0) || length <= 0.0) return out;
  tol = std::max(tol, 1e-7);
  double s = s0;
  const auto& segs = cl.segments();
  while (s < s1) {
    const double base = cl.closed() ? length * std::floor(s / length) : 0.0;
    std::size_t i = cl.segment_at(s - base);
    double seg_end = base + cl.segment_start_m(i + 1);
    if (seg_end <= s + 1e-12) {
      // s sits on the boundary: take the next segment
      i = (i + 1) % segs.size();
      const double b2 = (i == 0) ? base + length : base;
      seg_end = b2 + cl.segment_start_m(i + 1);
      if (seg_end <= s + 1e-12) break;
    }
    const double end = std::min(seg_end, s1);
    const Segment& seg = segs[i];
    const double k = std::max(std::abs(seg.curvature_start_1pm), std::abs(seg.curvature_end_1pm));
    double h = 1.0;
    if (k > 0.0) h = std::min(h, std::sqrt(8.0 * tol / (k * (1.0 + k * dmax))));
    const int n = std::max(1, static_cast<int>(std::ceil((end - s) / h)));
    for (int j = 1; j <= n; ++j) out.push_back(j == n ? end : s + (end - s) * j / n);
    s = end;
  }
  return out;
}

}  // namespace

std::vector<Eigen::Vector2d> Road::sample_offset(double road_lateral_m, double s0, double s1,
                                                 double max_chord_error_m) const {
  std::vector<Eigen::Vector2d> pts;
  if (centerline_.segments().empty()) return pts;
  for (double s : auriga::tracks::sample_stations(centerline_, s0, s1, max_chord_error_m, std::abs(road_lateral_m))) {
    pts.push_back(point_at(s, road_lateral_m));
  }
  return pts;
}

std::vector<double> Road::sample_stations(double s0, double s1, double max_chord_error_m,
                                          double max_abs_offset_m) const {
  if (centerline_.segments().empty()) return {};
  return auriga::tracks::sample_stations(centerline_, s0, s1, max_chord_error_m, max_abs_offset_m);
}

std::vector<MarkingPiece> Road::marking_pieces(double max_chord_error_m) const {
  std::vector<MarkingPiece> out;
  if (centerline_.segments().empty()) return out;
  const double length = length_m();
  const bool closed = centerline_.closed();
  // station spans of one layout each, in [0, length]: the whole road, or split at the highway
  // sections' ends (a section across a loop's seam splits there too)
  struct Span {
    double a, b;
    const LaneLayout* layout;
  };
  std::vector<Span> spans;
  if (highway_ranges_.empty()) {
    spans.push_back({0.0, length, &layout_});
  } else {
    std::vector<double> cuts = {0.0, length};
    for (const auto& [a, b] : highway_ranges_)
      for (double s : {a, b}) cuts.push_back(closed ? centerline_.normalize_station(s) : std::clamp(s, 0.0, length));
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
      if (cuts[i + 1] > cuts[i]) spans.push_back({cuts[i], cuts[i + 1], &layout_at(0.5 * (cuts[i] + cuts[i + 1]))});
  }
  for (int m = 0; m <= layout_.lane_count; ++m) {
    for (const Span& span : spans) {
      const Marking mk = span.layout->resolved_markings()[static_cast<std::size_t>(m)];
      if (mk.style == MarkingStyle::None) continue;
      const double off = span.layout->marking_offset_m(m);
      const double hw = 0.5 * mk.width_m;
      MarkingStyle piece_style = mk.style;
      auto add = [&](double a, double b) {
        MarkingPiece piece;
        piece.marking = m;
        piece.station_begin_m = a;
        piece.station_end_m = b;
        piece.offset_m = off;
        piece.width_m = mk.width_m;
        piece.style = piece_style;
        for (double s : auriga::tracks::sample_stations(centerline_, a, b, max_chord_error_m, std::abs(off) + hw)) {
          piece.left_edge.push_back(point_at(s, off + hw));
          piece.right_edge.push_back(point_at(s, off - hw));
        }
        out.push_back(std::move(piece));
      };
      if (mk.style == MarkingStyle::Solid) {
        // the BFMC rulebook: the lane's line in front of a parking zone's bays is dashed (the
        // layout's dash pattern, the first dash at the zone's first end line); solid elsewhere
        std::vector<std::pair<double, double>> zones;
        for (const ParkingZone& z : features_.parking) {
          if ((z.side == RoadSide::Right ? 0 : span.layout->lane_count) != m) continue;
          const double a = z.station_m, b = z.station_m + z.length_m();
          if (a < span.b && b > span.a) zones.push_back({std::max(a, span.a), std::min(b, span.b)});
        }
        std::sort(zones.begin(), zones.end());
        Marking dash = mk;
        for (const Marking& o : span.layout->resolved_markings())
          if (o.style == MarkingStyle::Dashed) {
            dash.dash_on_m = o.dash_on_m;
            dash.dash_off_m = o.dash_off_m;
            break;
          }
        double at = span.a;
        for (const auto& [za, zb] : zones) {
          if (za > at + 1e-9) add(at, za);
          piece_style = MarkingStyle::Dashed;
          for (double a = za; a < zb - 1e-9; a += dash.dash_on_m + dash.dash_off_m) add(a, std::min(a + dash.dash_on_m, zb));
          piece_style = MarkingStyle::Solid;
          at = std::max(at, zb);
        }
        if (span.b > at + 1e-9) add(at, span.b);
        continue;
      }
      // dashes start at k * period; on a loop a dash is kept only if it ends at least half a
      // gap before the seam, so the seam never merges two dashes; a span's ends cut its dashes
      const double period = mk.dash_on_m + mk.dash_off_m;
      for (long k = static_cast<long>(std::floor(span.a / period));; ++k) {
        const double a = static_cast<double>(k) * period;
        if (a >= span.b) break;
        double b = a + mk.dash_on_m;
        if (closed) {
          if (b > length - 0.5 * mk.dash_off_m) break;
        } else {
          b = std::min(b, length);
        }
        const double a1 = std::max(a, span.a), b1 = std::min(b, span.b);
        if (b1 - a1 > 1e-9) add(a1, b1);
      }
    }
  }
  return out;
}

TightestBend tightest_bend(const Road& road, double d) {
  TightestBend out;
  out.radius_m = std::numeric_limits<double>::infinity();
  const Centerline& c = road.centerline();
  for (std::size_t i = 0; i < c.segments().size(); ++i) {
    const Segment& seg = c.segments()[i];
    for (int end = 0; end < 2; ++end) {
      const double k = end == 0 ? seg.curvature_start_1pm : seg.curvature_end_1pm;
      if (k == 0.0) continue;
      const double r = std::max(0.0, 1.0 / std::abs(k) - (k > 0.0 ? d : -d));
      if (r < out.radius_m) {
        out.radius_m = r;
        out.station_m = c.segment_start_m(i) + (end == 0 ? 0.0 : seg.length_m);
        out.left = k > 0.0;
      }
    }
  }
  return out;
}

}  // namespace auriga::tracks
