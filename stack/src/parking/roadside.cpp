// RoadsideMapper and find_gap: the side sensor's readings against distance, cleaned, and the
// free stretches in them.
#include <algorithm>
#include <cmath>

#include "auriga/stack/parking.hpp"

namespace auriga::stack {

void RoadsideMapper::add(double s_m, double range_m, bool valid, double y_m) {
  DepthPoint p;
  p.s_m = s_m;
  p.y_m = y_m;
  p.raw_valid = valid && std::isfinite(range_m) && range_m <= c_.max_depth_m;
  p.raw_m = p.raw_valid ? std::max(0.0, range_m) : c_.max_depth_m;
  p.depth_m = p.raw_m;
  points_.push_back(p);
}

namespace {

struct Run {
  std::size_t first = 0, last = 0;  // sample indices, inclusive
  bool obstacle = false;
};

std::vector<Run> runs_of(const std::vector<DepthPoint>& pts, double free_depth) {
  std::vector<Run> runs;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const bool obst = pts[i].depth_m < free_depth;
    if (runs.empty() || runs.back().obstacle != obst) runs.push_back({i, i, obst});
    else runs.back().last = i;
  }
  return runs;
}

double median3(double a, double b, double c) { return std::max(std::min(a, b), std::min(std::max(a, b), c)); }

}  // namespace

std::vector<DepthPoint> RoadsideMapper::profile() const {
  std::vector<DepthPoint> out = points_;
  const std::size_t n = out.size();
  // a lone depth outlier on an obstacle: the median of it and its two neighbours
  constexpr double kOutlier = 0.05;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const DepthPoint &a = points_[i - 1], &b = points_[i], &c = points_[i + 1];
    if (!(a.raw_valid && b.raw_valid && c.raw_valid)) continue;
    const double m = median3(a.raw_m, b.raw_m, c.raw_m);
    if (std::abs(b.raw_m - m) > kOutlier) {
      out[i].depth_m = m;
      out[i].repaired = true;
    }
  }
  // short runs between two runs of the other kind: spikes in a gap, dropouts on a car; their
  // depth interpolated between the samples either side (linear in distance). The shortest run
  // goes first and its neighbours merge with it, so that a spike next to a car's first readings
  // is removed before those readings are judged (a car's end is never taken for noise because
  // a spike cut it short)
  std::vector<Run> runs = runs_of(out, c_.free_depth_m);
  auto len = [&](const Run& r) { return out[r.last].s_m - out[r.first].s_m; };
  while (runs.size() >= 3) {
    std::size_t best = 0;
    double best_len = c_.glitch_length_m;
    for (std::size_t r = 1; r + 1 < runs.size(); ++r)
      if (len(runs[r]) < best_len) {
        best_len = len(runs[r]);
        best = r;
      }
    if (best == 0) break;
    const Run& run = runs[best];
    const DepthPoint &a = out[runs[best - 1].last], &b = out[runs[best + 1].first];
    const double span = b.s_m - a.s_m;
    for (std::size_t i = run.first; i <= run.last; ++i) {
      const double w = span > 0.0 ? (out[i].s_m - a.s_m) / span : 0.5;
      out[i].depth_m = a.depth_m + w * (b.depth_m - a.depth_m);
      out[i].repaired = true;
    }
    Run merged{runs[best - 1].first, runs[best + 1].last, runs[best - 1].obstacle};
    runs.erase(runs.begin() + static_cast<long>(best) - 1, runs.begin() + static_cast<long>(best) + 2);
    runs.insert(runs.begin() + static_cast<long>(best) - 1, merged);
  }
  return out;
}

GapResult find_gap(const std::vector<DepthPoint>& profile, const ParkingConfig& c, const GapQuery& q) {
  GapResult res;
  if (profile.empty()) return res;
  // the nearest return of the sensor's cone: a car's end shows up this much early / late
  const double half_fov_tan = std::tan(0.5 * c.side_fov_rad);
  const auto& p = profile;
  std::vector<Run> runs = runs_of(p, c.free_depth_m);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const Run& run = runs[r];
    if (run.obstacle) continue;
    Gap g;
    g.open_start = r == 0;
    g.open_end = r + 1 == runs.size();
    // an edge halfway between the last obstacle reading and the first free one, then moved
    // out by the cone's reach at the neighbour's depth
    if (g.open_start) {
      g.start_m = p[run.first].s_m;
    } else {
      const DepthPoint& o = p[run.first - 1];
      g.start_m = 0.5 * (o.s_m + p[run.first].s_m) - o.depth_m * half_fov_tan;
    }
    if (g.open_end) {
      g.end_m = p[run.last].s_m;
    } else {
      const DepthPoint& o = p[run.last + 1];
      g.end_m = 0.5 * (o.s_m + p[run.last].s_m) + o.depth_m * half_fov_tan;
    }
    if (g.end_m <= q.from_m) continue;
    if (g.start_m < q.from_m) {
      g.start_m = q.from_m;
      g.open_start = true;
    }
    // the neighbours' sides: the median depth of each one's readings next to the stretch, the
    // nearer of the two (a neighbour parked closer to the lane is the one to clear)
    auto median = [](std::vector<double> d) {
      if (d.empty()) return 0.0;
      std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
      return d[d.size() / 2];
    };
    std::vector<double> before, after;
    for (std::size_t i = run.first; i-- > 0 && p[run.first].s_m - p[i].s_m < 0.3;)
      if (p[i].depth_m < c.free_depth_m) before.push_back(p[i].depth_m);
    for (std::size_t i = run.last + 1; i < p.size() && p[i].s_m - p[run.last].s_m < 0.3; ++i)
      if (p[i].depth_m < c.free_depth_m) after.push_back(p[i].depth_m);
    const double db = median(before), da = median(after);
    g.neighbour_depth_m = db > 0.0 && da > 0.0 ? std::min(db, da) : std::max(db, da);
    // each neighbour's side as a line y = a + b s through its mapped points (the sensor's y
    // less the depth), the first few cm next to the gap left out (there the cone sees the
    // car's end at a slant); its corner is the nearer to the lane of the line's value at the
    // gap's edge and the points' median (a noisy or steep fit never moves it away)
    auto face = [&](std::size_t from, std::size_t to, double edge_s, double* corner_y, double* slope) {
      double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
      std::vector<double> ys;
      for (std::size_t i = from; i < to; ++i) {
        if (p[i].depth_m >= c.free_depth_m) continue;
        const double d = std::abs(p[i].s_m - edge_s);
        if (d > 0.3) continue;
        const double y = p[i].y_m - p[i].depth_m;
        ys.push_back(y);
        if (d < 0.06) continue;
        n += 1;
        sx += p[i].s_m;
        sy += y;
        sxx += p[i].s_m * p[i].s_m;
        sxy += p[i].s_m * y;
      }
      if (ys.empty()) return false;
      const double med = median(ys);
      *corner_y = med;
      *slope = 0.0;
      const double den = n * sxx - sx * sx;
      if (n >= 8 && std::abs(den) > 1e-12) {
        const double b = (n * sxy - sx * sy) / den;
        if (std::abs(b) < 0.12) {
          *slope = b;
          *corner_y = std::max(med, (sy - b * sx) / n + b * edge_s);
        }
      }
      return true;
    };
    if (!g.open_start) {
      const std::size_t lo = run.first;
      std::size_t from = lo;
      while (from > 0 && p[lo].s_m - p[from - 1].s_m < 0.31) --from;
      g.has_rear_face = face(from, lo, g.start_m, &g.rear_face_y_m, &g.rear_face_slope);
    }
    if (!g.open_end) {
      std::size_t to = run.last + 1;
      while (to < p.size() && p[to].s_m - p[run.last].s_m < 0.31) ++to;
      g.has_front_face = face(run.last + 1, to, g.end_m, &g.front_face_y_m, &g.front_face_slope);
    }
    res.stretches.push_back(g);
    if (res.found) continue;
    // a stretch still open at the mapped end is taken once it is long enough with room to spare
    // (what lies beyond is unknown): its end is then where mapping stands
    const double need = q.min_length_m + (g.open_end ? q.open_end_extra_m : 0.0);
    if (g.length_m() >= need - 1e-9) {
      res.found = true;
      res.gap = g;
    }
  }
  return res;
}

}  // namespace auriga::stack
