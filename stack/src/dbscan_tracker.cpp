#include <algorithm>
#include <cmath>
#include <limits>

#include "auriga/stack/lane.hpp"
#include "check.hpp"

namespace auriga::stack {

void validate(const DbscanConfig& c) {
  detail::check_range("dbscan.eps_m", c.eps_m, 0.001, 0.5);
  detail::check_int("dbscan.min_points", c.min_points, 1, 1000);
  detail::check_int("dbscan.min_cluster_pixels", c.min_cluster_pixels, 1, 100000);
  detail::check_range("dbscan.link_distance_m", c.link_distance_m, 0.001, 2.0);
}

DbscanTracker::DbscanTracker(const DbscanConfig& config, double m_per_px) : config_(config) {
  validate(config_);
  detail::check_range("dbscan m_per_px", m_per_px, 1e-4, 1.0);
  eps_px_ = std::max(1.0, config_.eps_m / m_per_px);
  link_px_ = config_.link_distance_m / m_per_px;
}

void DbscanTracker::track(const cv::Mat& binary, const BasePoints& base, LaneTracks& out) {
  out.left.clear();
  out.right.clear();
  out.clusters = 0;
  if (binary.empty() || binary.type() != CV_8UC1) return;
  out.left.found = base.left_found;
  out.right.found = base.right_found;

  // white pixels and a grid index with cells of eps
  points_.clear();
  for (int r = 0; r < binary.rows; ++r) {
    const uchar* p = binary.ptr<uchar>(r);
    for (int c = 0; c < binary.cols; ++c)
      if (p[c]) points_.emplace_back(c, r);
  }
  const int n = static_cast<int>(points_.size());
  if (n == 0) return;
  const int cell = static_cast<int>(std::ceil(eps_px_));
  const int gcols = binary.cols / cell + 1, grows = binary.rows / cell + 1;
  cell_head_.assign(static_cast<size_t>(gcols) * grows, -1);
  next_.assign(static_cast<size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    const size_t g = static_cast<size_t>(points_[i].y / cell) * gcols + points_[i].x / cell;
    next_[static_cast<size_t>(i)] = cell_head_[g];
    cell_head_[g] = i;
  }
  const double eps2 = eps_px_ * eps_px_;
  auto region = [&](int i) {
    neighbours_.clear();
    const cv::Point p = points_[static_cast<size_t>(i)];
    const int gx = p.x / cell, gy = p.y / cell;
    for (int y = std::max(0, gy - 1); y <= std::min(grows - 1, gy + 1); ++y)
      for (int x = std::max(0, gx - 1); x <= std::min(gcols - 1, gx + 1); ++x)
        for (int j = cell_head_[static_cast<size_t>(y) * gcols + x]; j >= 0; j = next_[static_cast<size_t>(j)]) {
          const cv::Point d = points_[static_cast<size_t>(j)] - p;
          if (d.x * d.x + d.y * d.y <= eps2) neighbours_.push_back(j);
        }
  };

  // classic DBSCAN: -2 unvisited, -1 noise, >= 0 cluster id
  label_.assign(static_cast<size_t>(n), -2);
  int clusters = 0;
  for (int i = 0; i < n; ++i) {
    if (label_[static_cast<size_t>(i)] != -2) continue;
    region(i);
    if (static_cast<int>(neighbours_.size()) < config_.min_points) {
      label_[static_cast<size_t>(i)] = -1;
      continue;
    }
    const int id = clusters++;
    label_[static_cast<size_t>(i)] = id;
    queue_.assign(neighbours_.begin(), neighbours_.end());
    for (size_t q = 0; q < queue_.size(); ++q) {
      const int j = queue_[q];
      int& lj = label_[static_cast<size_t>(j)];
      if (lj == -1) lj = id;  // border point
      if (lj != -2) continue;
      lj = id;
      region(j);
      if (static_cast<int>(neighbours_.size()) >= config_.min_points)
        queue_.insert(queue_.end(), neighbours_.begin(), neighbours_.end());
    }
  }
  out.clusters = clusters;
  if (clusters == 0) return;

  // per cluster: size, bottom (max row) and top (min row) points
  struct Info {
    int size = 0;
    int bottom_row = -1, top_row = std::numeric_limits<int>::max();
    double bottom_col_sum = 0.0, top_col_sum = 0.0;
    int bottom_n = 0, top_n = 0;
    int lane = 0;
  };
  std::vector<Info> info(static_cast<size_t>(clusters));
  for (int i = 0; i < n; ++i) {
    const int id = label_[static_cast<size_t>(i)];
    if (id < 0) continue;
    Info& c = info[static_cast<size_t>(id)];
    const cv::Point p = points_[static_cast<size_t>(i)];
    ++c.size;
    if (p.y > c.bottom_row) {
      c.bottom_row = p.y;
      c.bottom_col_sum = 0.0;
      c.bottom_n = 0;
    }
    if (p.y == c.bottom_row) {
      c.bottom_col_sum += p.x;
      ++c.bottom_n;
    }
    if (p.y < c.top_row) {
      c.top_row = p.y;
      c.top_col_sum = 0.0;
      c.top_n = 0;
    }
    if (p.y == c.top_row) {
      c.top_col_sum += p.x;
      ++c.top_n;
    }
  }
  std::vector<int> order;
  for (int id = 0; id < clusters; ++id)
    if (info[static_cast<size_t>(id)].size >= config_.min_cluster_pixels) order.push_back(id);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return info[static_cast<size_t>(a)].bottom_row > info[static_cast<size_t>(b)].bottom_row;
  });

  // chain clusters to lanes from the bottom up, starting at the base points
  cv::Point2d end[2] = {{base.left_col, base.left_row}, {base.right_col, base.right_row}};
  const bool active[2] = {base.left_found, base.right_found};
  for (int id : order) {
    Info& c = info[static_cast<size_t>(id)];
    const cv::Point2d bottom(c.bottom_col_sum / c.bottom_n, c.bottom_row);
    int best = 0;
    double best_d = link_px_;
    for (int lane = 0; lane < 2; ++lane) {
      if (!active[lane]) continue;
      const double d = cv::norm(bottom - end[lane]);
      if (d <= best_d) {
        best_d = d;
        best = lane + 1;
      }
    }
    if (best == 0) continue;
    c.lane = best;
    end[best - 1] = {c.top_col_sum / c.top_n, static_cast<double>(c.top_row)};
    LaneTrack& t = best == 1 ? out.left : out.right;
    t.steps.push_back({cv::Point2f(static_cast<float>(bottom.x), static_cast<float>(bottom.y)), 0.0f, c.size});
  }
  for (int i = 0; i < n; ++i) {
    const int id = label_[static_cast<size_t>(i)];
    if (id < 0) continue;
    const int lane = info[static_cast<size_t>(id)].lane;
    if (lane == 1) out.left.pixels.push_back(points_[static_cast<size_t>(i)]);
    if (lane == 2) out.right.pixels.push_back(points_[static_cast<size_t>(i)]);
  }
}

}  // namespace auriga::stack
