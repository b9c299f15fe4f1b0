#include <algorithm>
#include <cmath>
#include <numbers>

#include "auriga/stack/lane.hpp"
#include "check.hpp"

namespace auriga::stack {

void validate(const RibbonConfig& c) {
  detail::check_range("ribbon.square_half_m", c.square_half_m, 0.002, 0.5);
  detail::check_range("ribbon.ribbon_ahead_m", c.ribbon_ahead_m, 0.004, 1.0);
  detail::check_range("ribbon.ribbon_behind_m", c.ribbon_behind_m, 0.002, 1.0);
  detail::check_range("ribbon.ribbon_side_m", c.ribbon_side_m, 0.004, 1.0);
  if (c.ribbon_ahead_m <= c.square_half_m)
    detail::fail("ribbon.ribbon_ahead_m", c.ribbon_ahead_m, "must exceed ribbon.square_half_m (the ribbon surrounds the square)");
  if (c.ribbon_side_m <= c.square_half_m)
    detail::fail("ribbon.ribbon_side_m", c.ribbon_side_m, "must exceed ribbon.square_half_m (the ribbon surrounds the square)");
  if (c.ribbon_behind_m > c.ribbon_ahead_m)
    detail::fail("ribbon.ribbon_behind_m", c.ribbon_behind_m, "must not exceed ribbon.ribbon_ahead_m (the pear looks ahead)");
  detail::check_int("ribbon.min_ribbon_pixels", c.min_ribbon_pixels, 1, 10000);
  detail::check_int("ribbon.max_steps", c.max_steps, 1, 10000);
  detail::check_int("ribbon.heading_bins", c.heading_bins, 4, 360);
  detail::check_range("ribbon.heading_smoothing", c.heading_smoothing, 0.0, 0.95);
  detail::check_range("ribbon.gap_bridge_m", c.gap_bridge_m, 0.0, 1.0);
  detail::check_range("ribbon.gap_bridge_side_m", c.gap_bridge_side_m, 0.0, 0.5);
}

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// rad: the move after a bridged gap may turn this much from the heading before it
constexpr double kBridgeTurnRad = 0.5;

// inside the pear: half ellipse ahead (semi-axis a_ahead), half ellipse behind (a_behind)
bool inside_pear(double u, double v, double ahead, double behind, double side) {
  const double a = u >= 0.0 ? ahead : behind;
  return (u * u) / (a * a) + (v * v) / (side * side) <= 1.0;
}

double wrap_angle(double a) {
  a = std::fmod(a + std::numbers::pi, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a - std::numbers::pi;
}

}  // namespace

RibbonTracker::RibbonTracker(const RibbonConfig& config, double m_per_px) : config_(config), m_per_px_(m_per_px) {
  validate(config_);
  detail::check_range("ribbon m_per_px", m_per_px, 1e-4, 1.0);
  square_half_px_ = std::max(1, static_cast<int>(std::lround(config_.square_half_m / m_per_px)));
  const double ahead = config_.ribbon_ahead_m / m_per_px, behind = config_.ribbon_behind_m / m_per_px,
               side = config_.ribbon_side_m / m_per_px;
  reach_px_ = static_cast<int>(std::ceil(std::max({ahead, behind, side})));
  ahead_px_ = ahead;
  bridge_px_ = config_.gap_bridge_m / m_per_px;
  bridge_side_px_ = config_.gap_bridge_side_m / m_per_px;
  ribbons_.assign(static_cast<size_t>(config_.heading_bins), {});
  for (int k = 0; k < config_.heading_bins; ++k) {
    const double psi = kTwoPi * k / config_.heading_bins;
    // forward and left unit vectors in image (col, row) axes
    const double fc = -std::sin(psi), fr = -std::cos(psi), lc = -std::cos(psi), lr = std::sin(psi);
    auto& list = ribbons_[static_cast<size_t>(k)];
    for (int dr = -reach_px_; dr <= reach_px_; ++dr) {
      for (int dc = -reach_px_; dc <= reach_px_; ++dc) {
        if (std::abs(dc) <= square_half_px_ && std::abs(dr) <= square_half_px_) continue;
        const double u = dc * fc + dr * fr, v = dc * lc + dr * lr;
        if (inside_pear(u, v, ahead, behind, side))
          list.push_back({static_cast<int16_t>(dc), static_cast<int16_t>(dr)});
      }
    }
  }
}

std::vector<cv::Point2f> RibbonTracker::ribbon_outline(float heading_rad, int points) const {
  std::vector<cv::Point2f> out;
  const double ahead = config_.ribbon_ahead_m / m_per_px_, behind = config_.ribbon_behind_m / m_per_px_,
               side = config_.ribbon_side_m / m_per_px_;
  const double fc = -std::sin(heading_rad), fr = -std::cos(heading_rad), lc = -std::cos(heading_rad),
               lr = std::sin(heading_rad);
  for (int i = 0; i < points; ++i) {
    const double t = kTwoPi * i / points;
    const double u = std::cos(t) * (std::cos(t) >= 0.0 ? ahead : behind), v = std::sin(t) * side;
    out.emplace_back(static_cast<float>(u * fc + v * lc), static_cast<float>(u * fr + v * lr));
  }
  return out;
}

void RibbonTracker::track(const cv::Mat& binary, const BasePoints& base, LaneTracks& out) {
  out.left.clear();
  out.right.clear();
  out.clusters = 0;
  if (binary.empty() || binary.type() != CV_8UC1) return;
  labels_.create(binary.size(), CV_8UC1);
  labels_.setTo(0);
  // the first square sits with its lower edge on the lowest white pixel of the base band
  auto start = [&](double row) { return std::clamp(row - square_half_px_, 0.0, binary.rows - 1.0); };
  // the lane that starts nearer the car goes first: on a sharp turn one marking can sweep through
  // both base regions, and the lane it reaches first owns it
  const bool right_first = base.right_found && (!base.left_found || base.right_row > base.left_row);
  // the first ribbon looks along the markings' direction the base-point histogram found (its
  // slope, columns per row up the image: heading atan(slope), positive left)
  const double h0 = config_.start_along_slope ? std::atan(base.slope) : 0.0;
  if (right_first) track_one(binary, base.right_col, start(base.right_row), h0, 2, out.right);
  if (base.left_found) track_one(binary, base.left_col, start(base.left_row), h0, 1, out.left);
  if (base.right_found && !right_first) track_one(binary, base.right_col, start(base.right_row), h0, 2, out.right);
}

void RibbonTracker::track_one(const cv::Mat& binary, double col, double row, double heading0, uint8_t label,
                              LaneTrack& out) {
  out.found = true;
  const int cols = binary.cols, rows = binary.rows, s = square_half_px_, reach = reach_px_;
  const size_t bstep = binary.step, lstep = labels_.step;
  const uchar* bin = binary.data;
  uchar* lab = labels_.data;
  const int bins = config_.heading_bins;
  double heading = heading0;
  // a bridged square stays only if the track runs on from it in the heading it had before the
  // gap (the next dash), not turned aside (a stop line or a bay's end line across the corridor)
  bool bridged = false;
  double bridge_heading = 0.0;
  auto undo_bridge = [&]() {
    const TrackStep& last = out.steps.back();
    for (int i = 0; i < last.captured; ++i) {
      const cv::Point q = out.pixels.back();
      lab[q.y * lstep + q.x] = 0;
      out.pixels.pop_back();
    }
    out.steps.pop_back();
  };
  for (int step = 0; step < config_.max_steps; ++step) {
    const int cx = static_cast<int>(std::lround(col)), cy = static_cast<int>(std::lround(row));
    // the square assigns its free white pixels to this lane
    int captured = 0;
    for (int r = std::max(0, cy - s); r <= std::min(rows - 1, cy + s); ++r) {
      const uchar* b = bin + r * bstep;
      uchar* l = lab + r * lstep;
      for (int c = std::max(0, cx - s); c <= std::min(cols - 1, cx + s); ++c) {
        if (b[c] && !l[c]) {
          l[c] = label;
          out.pixels.emplace_back(c, r);
          ++captured;
        }
      }
    }
    out.steps.push_back({cv::Point2f(static_cast<float>(col), static_cast<float>(row)), static_cast<float>(heading), captured});

    // the ribbon of the current heading: mean of its free white pixels
    int bin_index = static_cast<int>(std::lround(wrap_angle(heading) / kTwoPi * bins));
    bin_index = ((bin_index % bins) + bins) % bins;
    const auto& ribbon = ribbons_[static_cast<size_t>(bin_index)];
    long sum_c = 0, sum_r = 0;
    int n = 0;
    if (cx - reach >= 0 && cy - reach >= 0 && cx + reach < cols && cy + reach < rows) {
      const uchar* b0 = bin + cy * bstep + cx;
      const uchar* l0 = lab + cy * lstep + cx;
      for (const Offset& o : ribbon) {
        const std::ptrdiff_t ob = o.dr * static_cast<std::ptrdiff_t>(bstep) + o.dc;
        const std::ptrdiff_t ol = o.dr * static_cast<std::ptrdiff_t>(lstep) + o.dc;
        if (b0[ob] && !l0[ol]) {
          sum_c += o.dc;
          sum_r += o.dr;
          ++n;
        }
      }
    } else {
      for (const Offset& o : ribbon) {
        const int c = cx + o.dc, r = cy + o.dr;
        if (c < 0 || r < 0 || c >= cols || r >= rows) continue;
        if (bin[r * bstep + c] && !lab[r * lstep + c]) {
          sum_c += o.dc;
          sum_r += o.dr;
          ++n;
        }
      }
    }
    if (n < config_.min_ribbon_pixels) {
      // a gap longer than the ribbon's reach: the nearest free white pixel on along the heading
      if (bridge_px_ <= 0.0) break;
      const double fc = -std::sin(heading), fr = -std::cos(heading), lc = -std::cos(heading), lr = std::sin(heading);
      const int side_px = static_cast<int>(std::lround(bridge_side_px_));
      bool found = false;
      for (int d = static_cast<int>(std::ceil(ahead_px_)); d <= static_cast<int>(ahead_px_ + bridge_px_) && !found; ++d)
        for (int j = 0; j <= 2 * side_px && !found; ++j) {
          const int k = (j + 1) / 2 * (j % 2 ? 1 : -1);  // 0, 1, -1, 2, -2, ...
          const int c = static_cast<int>(std::lround(cx + d * fc + k * lc)), r = static_cast<int>(std::lround(cy + d * fr + k * lr));
          if (c < 0 || r < 0 || c >= cols || r >= rows) continue;
          if (bin[r * bstep + c] && !lab[r * lstep + c]) {
            // the next square's near edge on that pixel
            sum_c = c + static_cast<long>(std::lround(s * fc)) - cx;
            sum_r = r + static_cast<long>(std::lround(s * fr)) - cy;
            found = true;
          }
        }
      if (!found) break;
      n = 1;
      // (a bridged square that captured a whole dash has an empty ribbon too: it bridges on)
      bridged = true;
      bridge_heading = heading;
    } else if (bridged) {
      const double dc = static_cast<double>(sum_c) / n, dr = static_cast<double>(sum_r) / n;
      if (std::abs(wrap_angle(std::atan2(-dc, -dr) - bridge_heading)) > kBridgeTurnRad) {
        undo_bridge();
        break;
      }
      bridged = false;
    }
    const double dc = static_cast<double>(sum_c) / n, dr = static_cast<double>(sum_r) / n;
    if (dc * dc + dr * dr < 0.25) break;  // no progress
    const double move_heading = std::atan2(-dc, -dr);
    heading = wrap_angle(move_heading + config_.heading_smoothing * wrap_angle(heading - move_heading));
    col = cx + dc;
    row = cy + dr;
    if (col < 0.0 || row < 0.0 || col > cols - 1.0 || row > rows - 1.0) break;
  }
}

}  // namespace auriga::stack
