#include "auriga/sim/parking.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "auriga/sim/plot.hpp"
#include "auriga/tracks/features.hpp"
#include "auriga/tracks/io.hpp"

namespace auriga::sim {

namespace fs = std::filesystem;

std::array<std::array<double, 2>, 4> Footprint::corners() const {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad), hl = 0.5 * length_m, hw = 0.5 * width_m;
  std::array<std::array<double, 2>, 4> out;
  const double u[4] = {-hl, hl, hl, -hl}, v[4] = {-hw, -hw, hw, hw};
  for (int i = 0; i < 4; ++i) out[i] = {x_m + c * u[i] - s * v[i], y_m + s * u[i] + c * v[i]};
  return out;
}

namespace {

double point_segment(const std::array<double, 2>& p, const std::array<double, 2>& a, const std::array<double, 2>& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0.0 ? std::clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
}

// separating axis test on the four edge normals
bool overlap(const Footprint& a, const Footprint& b) {
  const auto ca = a.corners(), cb = b.corners();
  for (const Footprint* f : {&a, &b}) {
    for (double ang : {f->yaw_rad, f->yaw_rad + M_PI / 2}) {
      const double nx = std::cos(ang), ny = std::sin(ang);
      double a0 = 1e18, a1 = -1e18, b0 = 1e18, b1 = -1e18;
      for (const auto& p : ca) {
        a0 = std::min(a0, p[0] * nx + p[1] * ny);
        a1 = std::max(a1, p[0] * nx + p[1] * ny);
      }
      for (const auto& p : cb) {
        b0 = std::min(b0, p[0] * nx + p[1] * ny);
        b1 = std::max(b1, p[0] * nx + p[1] * ny);
      }
      if (a1 < b0 || b1 < a0) return false;
    }
  }
  return true;
}

}  // namespace

double footprint_distance(const Footprint& a, const Footprint& b) {
  if (overlap(a, b)) return 0.0;
  const auto ca = a.corners(), cb = b.corners();
  double d = 1e18;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      d = std::min(d, point_segment(ca[i], cb[j], cb[(j + 1) % 4]));
      d = std::min(d, point_segment(cb[i], ca[j], ca[(j + 1) % 4]));
    }
  return d;
}

ParkingJudgeConfig parking_judge_config(const tracks::Road& road, double body_length_m, double body_width_m,
                                        double body_centre_x_m) {
  ParkingJudgeConfig c;
  const auto& lay = road.layout();
  const auto marks = lay.resolved_markings();
  const int lane = lay.driving_lane;
  // the bay: one lane deep beyond the driving lane's right marking
  const double right_marking = lay.marking_offset_m(lane);
  const double w = marks[static_cast<std::size_t>(lane)].width_m;
  c.bay_depth_m = lay.lane_width_m;
  c.bay_lateral_m = right_marking - 0.5 * w - 0.5 * lay.lane_width_m;
  c.body_length_m = body_length_m;
  c.body_width_m = body_width_m;
  c.body_centre_x_m = body_centre_x_m;
  return c;
}

ParkingJudge::ParkingJudge(const ParkingJudgeConfig& c, const tracks::Road& road,
                           const std::vector<tracks::Prop>& props)
    : c_(c), road_(road) {
  for (const auto& p : props) {
    if (p.kind != tracks::PropKind::Box) continue;
    cars_.push_back({p.x_m, p.y_m, p.yaw_rad, p.length_m, p.width_m});
    car_ids_.push_back(p.id);
  }
  m_.enabled = true;
  // the road's parking zones, when it has them: their bays are the truth
  for (int z = 0; z < static_cast<int>(road.features().parking.size()); ++z)
    for (const auto& b : tracks::parking_bays(road, z)) bays_.push_back(b.box);
  if (!bays_.empty()) {
    const auto& b = bays_.front();
    c_.bay_lateral_m = 0.5 * (b.lateral_min_m + b.lateral_max_m);
    c_.bay_depth_m = b.lateral_max_m - b.lateral_min_m;
    c_.bay_length_m = b.station_end_m - b.station_begin_m;
  }
}

Footprint ParkingJudge::body(const TickRecord& r) const {
  return {r.x_m + c_.body_centre_x_m * std::cos(r.yaw_rad), r.y_m + c_.body_centre_x_m * std::sin(r.yaw_rad),
          r.yaw_rad, c_.body_length_m, c_.body_width_m};
}

void ParkingJudge::update(const TickRecord& r, stack::ParkingPhase phase) {
  using P = stack::ParkingPhase;
  const std::string name = stack::to_string(phase);
  const bool active = phase != P::Idle;
  if (active && !requested_) {
    requested_ = true;
    m_.requested = true;
    // the stack's road frame starts at the rear axle here, along the road
    request_x_ = r.x_m;
    request_y_ = r.y_m;
    request_heading_ = road_.project(Eigen::Vector2d(r.x_m, r.y_m)).heading_rad;
  }
  if (phase == P::Declined) m_.declined = true;
  const bool maneuvering =
      active && phase != P::Search && phase != P::Plan && phase != P::Approach && phase != P::Declined;
  if (active) {
    if (r.events.find("contact:") != std::string::npos) {
      std::size_t pos = 0;
      while ((pos = r.events.find("contact:", pos)) != std::string::npos) {
        ++m_.collisions;
        pos += 8;
        if (parked_seen_) exit_contact_ = true;
      }
    }
    // direction changes of the truth (a dead band keeps standing still from counting)
    const int sign = r.speed_mps > 0.01 ? 1 : (r.speed_mps < -0.01 ? -1 : 0);
    if (sign != 0) {
      if (last_sign_ != 0 && sign != last_sign_) {
        ++m_.direction_changes;
        turns_.push_back({r.x_m, r.y_m});
      }
      last_sign_ = sign;
    }
    path_.push_back({r.x_m, r.y_m, r.yaw_rad, r.speed_mps < -0.01,
                     active && phase != P::Search && phase != P::Plan && phase != P::Approach});
  }
  if (maneuvering) {
    const Footprint b = body(r);
    for (const auto& car : cars_) {
      const double d = footprint_distance(b, car);
      if (d < 1.0 && (m_.min_clearance_m < 0.0 || d < m_.min_clearance_m)) m_.min_clearance_m = d;
    }
  }
  if (phase == P::ReverseIn && t_reverse_ < 0.0) t_reverse_ = r.t_s;
  if (phase == P::Parked && !parked_seen_) {
    parked_seen_ = true;
    parked_at_ = r;
    m_.reached_parked = true;
    m_.parking_time_s = t_reverse_ >= 0.0 ? r.t_s - t_reverse_ : 0.0;
    const Footprint b = body(r);
    const tracks::Frenet f = road_.project(Eigen::Vector2d(b.x_m, b.y_m));
    m_.lateral_offset_m = f.road_lateral_m - c_.bay_lateral_m;
    m_.heading_deg = std::remainder(r.yaw_rad - f.heading_rad, 2.0 * M_PI) * 180.0 / M_PI;
    // the neighbours: the nearest parked car behind and ahead in the bays' row
    double rear_s = -1e9, front_s = 1e9;
    int rear = -1, front = -1;
    for (std::size_t i = 0; i < cars_.size(); ++i) {
      const tracks::Frenet g = road_.project(Eigen::Vector2d(cars_[i].x_m, cars_[i].y_m), f.station_m);
      if (std::abs(g.road_lateral_m - c_.bay_lateral_m) > 0.5 * c_.bay_depth_m) continue;
      const double ds = g.station_m - f.station_m;
      if (ds < 0.0 && ds > rear_s) rear_s = ds, rear = static_cast<int>(i);
      if (ds >= 0.0 && ds < front_s) front_s = ds, front = static_cast<int>(i);
    }
    m_.clear_of_neighbours = true;
    if (rear >= 0) {
      m_.rear_clearance_m = footprint_distance(b, cars_[static_cast<std::size_t>(rear)]);
      m_.clear_of_neighbours = m_.clear_of_neighbours && m_.rear_clearance_m > 0.0;
    }
    if (front >= 0) {
      m_.front_clearance_m = footprint_distance(b, cars_[static_cast<std::size_t>(front)]);
      m_.clear_of_neighbours = m_.clear_of_neighbours && m_.front_clearance_m > 0.0;
    }
    if (rear >= 0 && front >= 0)
      m_.gap_m = footprint_distance(cars_[static_cast<std::size_t>(rear)], cars_[static_cast<std::size_t>(front)]);
    m_.parked = std::abs(m_.lateral_offset_m) <= 0.03 && std::abs(m_.heading_deg) <= 5.0 && m_.clear_of_neighbours;
  }
  if (parked_seen_ && r.events.find("parking:done") != std::string::npos) {
    m_.exit_ok = !exit_contact_;
    leaving_ = true;
  }
  // lane keeping took over: a contact before the car is 5 cm clear of every parked car still
  // belongs to the exit (last session's r0040 was handed over inside the bay and touched the car
  // ahead pulling out, uncounted)
  if (leaving_ && !active) {
    const Footprint b = body(r);
    double d = 1e9;
    for (const auto& car : cars_) d = std::min(d, footprint_distance(b, car));
    for (std::size_t pos = 0; (pos = r.events.find("contact:", pos)) != std::string::npos; pos += 8) {
      ++m_.collisions;
      m_.exit_ok = false;
    }
    if (d > 0.05) leaving_ = false;
  }
  last_phase_ = name;
}

Metrics::Parking ParkingJudge::metrics() const { return m_; }

namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}

void polygon(std::ostringstream& gp, int id, const std::array<std::array<double, 2>, 4>& c, double scale,
             const std::string& fill, const std::string& border, bool front = true) {
  gp << "set object " << id << " polygon from ";
  for (int i = 0; i <= 4; ++i) gp << (i ? " to " : "") << num(scale * c[i % 4][0]) << "," << num(scale * c[i % 4][1]);
  gp << (front ? " front" : " back") << " fc rgb '" << fill << "' fs solid 0.5 border lc rgb '" << border << "'\n";
}

}  // namespace

void ParkingJudge::write_fig11(const stack::ParkingSequence& seq, const fs::path& png, const std::string& title) const {
  const auto profile = seq.mapper().profile();
  const fs::path dir = png.parent_path();
  const std::string stem = png.stem().string();
  // the data: distance (m) against raw and interpolated depth (mm), out of range at 2000
  std::string csv = "s_m,raw_mm,depth_mm,repaired\n";
  char buf[96];
  for (const auto& p : profile) {
    std::snprintf(buf, sizeof buf, "%.4f,%.1f,%.1f,%d\n", p.s_m, 1000.0 * p.raw_m, 1000.0 * p.depth_m, p.repaired ? 1 : 0);
    csv += buf;
  }
  tracks::write_file_atomic(dir / (stem + ".csv"), csv);
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1100,520 font 'Sans,11'\n";
  gp << "if (!exists(\"outfile\")) outfile = '" << png.filename().string() << "'\n";
  gp << "set output outfile\n";
  gp << "set title '" << title << "' noenhanced\n";
  gp << "set xlabel 'road-frame distance since the parking sign was seen (m; encoder + IMU heading)'\n";
  gp << "set ylabel 'side depth (mm; 2000 = out of range)'\n";
  gp << "set yrange [0:2200]\nset grid\nset key outside right top\nset datafile separator ','\n";
  int id = 1;
  // the parked cars' true extents along the stack's distance (their sides' depth from the sensor)
  const double c = std::cos(request_heading_), s = std::sin(request_heading_);
  double xmin = profile.empty() ? 0.0 : profile.front().s_m, xmax = profile.empty() ? 1.0 : profile.back().s_m;
  for (const auto& car : cars_) {
    double lo = 1e9, hi = -1e9;
    for (const auto& k : car.corners()) {
      const double x = c * (k[0] - request_x_) + s * (k[1] - request_y_);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    if (hi < xmin - 0.5 || lo > xmax + 0.5) continue;
    gp << "set object " << id++ << " rect from " << num(lo) << ",0 to " << num(hi)
       << ",2200 back fc rgb '#fdd0a2' fs solid 0.6 noborder\n";
  }
  if (seq.gap().found || seq.plan().ok) {
    const auto& g = seq.gap().gap;
    gp << "set object " << id++ << " rect from " << num(g.start_m) << ",0 to " << num(g.end_m)
       << ",2200 back fc rgb '#b7e4b0' fs transparent solid 0.5 noborder\n";
    gp << "set label 1 'chosen gap " << num(g.length_m()) << " m' at " << num(0.5 * (g.start_m + g.end_m))
       << ",2120 center\n";
  }
  gp << "set arrow 1 from " << num(seq.sign_x_m()) << ",0 to " << num(seq.sign_x_m())
     << ",2200 nohead lc rgb '#d62728' dt 2\n";
  gp << "set label 2 'parking sign (estimated)' at " << num(seq.sign_x_m()) << ",1900 left offset 0.5,0\n";
  gp << "plot '" << stem << ".csv' using 1:2 skip 1 with points pt 7 ps 0.35 lc rgb '#7f7f7f' title 'raw',"
     << " '' using 1:3 skip 1 with lines lw 2 lc rgb '#1f77b4' title 'interpolated',"
     << " NaN with boxes fc rgb '#fdd0a2' fs solid 0.6 title 'parked cars (truth)',"
     << " NaN with boxes fc rgb '#b7e4b0' fs solid 0.5 title 'chosen gap'\n";
  const fs::path gpf = dir / (stem + ".gp");
  tracks::write_file_atomic(gpf, gp.str());
  run_gnuplot(gpf, png);
}

void ParkingJudge::write_fig12(const fs::path& png, const std::string& title) const {
  const fs::path dir = png.parent_path();
  const std::string stem = png.stem().string();
  std::string csv = "x_m,y_m,forward_x,forward_y,reverse_x,reverse_y\n";
  char buf[160];
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const auto& p : path_) {
    // forward and reverse stretches as two columns (NaN elsewhere) so they draw in two colours
    std::snprintf(buf, sizeof buf, "%.4f,%.4f,%s,%s,%s,%s\n", p.x, p.y, p.reverse ? "NaN" : num(p.x).c_str(),
                  p.reverse ? "NaN" : num(p.y).c_str(), p.reverse ? num(p.x).c_str() : "NaN",
                  p.reverse ? num(p.y).c_str() : "NaN");
    csv += buf;
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  }
  std::string turns = "x_m,y_m\n";
  for (const auto& t : turns_) {
    std::snprintf(buf, sizeof buf, "%.4f,%.4f\n", t[0], t[1]);
    turns += buf;
  }
  tracks::write_file_atomic(dir / (stem + ".csv"), csv);
  tracks::write_file_atomic(dir / (stem + "_turns.csv"), turns);
  std::ostringstream gp;
  gp << "set terminal pngcairo size 1100,620 font 'Sans,11'\n";
  gp << "if (!exists(\"outfile\")) outfile = '" << png.filename().string() << "'\n";
  gp << "set output outfile\n";
  gp << "set title '" << title << "' noenhanced\n";
  gp << "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset size ratio -1\nset grid\nset key outside right top\n";
  gp << "set datafile separator ','\n";
  int id = 1;
  // the view: the manoeuvre itself (from the stop before reversing to the merge), padded
  double mx0 = 1e9, mx1 = -1e9, my0 = 1e9, my1 = -1e9;
  for (const auto& p : path_)
    if (p.maneuvering) mx0 = std::min(mx0, p.x), mx1 = std::max(mx1, p.x), my0 = std::min(my0, p.y), my1 = std::max(my1, p.y);
  if (mx0 > mx1) mx0 = x0, mx1 = x1, my0 = y0, my1 = y1;
  const double pad = 0.6;
  gp << "set xrange [" << num(mx0 - pad) << ":" << num(mx1 + pad) << "]\n";
  gp << "set yrange [" << num(my0 - pad) << ":" << num(my1 + pad) << "]\n";
  auto near = [&](double x, double y) { return x > mx0 - 2 * pad && x < mx1 + 2 * pad && y > my0 - 2 * pad && y < my1 + 2 * pad; };
  // the bays of the road's zones; without zones, the row beside the lane where bays would be
  if (!bays_.empty()) {
    for (const auto& b : bays_) {
      const Eigen::Vector2d p[4] = {road_.point_at(b.station_begin_m, b.lateral_min_m),
                                    road_.point_at(b.station_end_m, b.lateral_min_m),
                                    road_.point_at(b.station_end_m, b.lateral_max_m),
                                    road_.point_at(b.station_begin_m, b.lateral_max_m)};
      if (!near(p[0].x(), p[0].y())) continue;
      std::array<std::array<double, 2>, 4> c;
      for (int i = 0; i < 4; ++i) c[i] = {p[i].x(), p[i].y()};
      polygon(gp, id++, c, 1.0, "#f0f0f0", "#555555", false);
    }
    gp << "set label 1 'bays' at graph 0.02, graph 0.04 tc rgb '#555555'\n";
  } else if (!path_.empty()) {
    const tracks::Frenet f0 = road_.project(Eigen::Vector2d(mx0, my0));
    const tracks::Frenet f1 = road_.project(Eigen::Vector2d(mx1, my1), f0.station_m);
    const double s0 = std::min(f0.station_m, f1.station_m) - 2 * pad, s1 = std::max(f0.station_m, f1.station_m) + 2 * pad;
    const double h = road_.project(road_.point_at(0.5 * (s0 + s1), c_.bay_lateral_m), 0.5 * (s0 + s1)).heading_rad;
    const Eigen::Vector2d mid = road_.point_at(0.5 * (s0 + s1), c_.bay_lateral_m);
    const Footprint row{mid.x(), mid.y(), h, s1 - s0, c_.bay_depth_m};
    polygon(gp, id++, row.corners(), 1.0, "#f0f0f0", "#555555", false);
    gp << "set label 1 'bay row' at graph 0.02, graph 0.04 tc rgb '#555555'\n";
  }
  for (const auto& car : cars_)
    if (near(car.x_m, car.y_m)) polygon(gp, id++, car.corners(), 1.0, "#fdae6b", "#a63603");
  if (parked_seen_) polygon(gp, id++, body(parked_at_).corners(), 1.0, "#9ecae1", "#08519c", false);
  gp << "plot '" << stem << ".csv' using 3:4 skip 1 with lines lw 2 lc rgb '#2ca02c' title 'rear axle, forward',"
     << " '' using 5:6 skip 1 with lines lw 2 lc rgb '#d62728' title 'rear axle, reverse',"
     << " '" << stem << "_turns.csv' using 1:2 skip 1 with points pt 7 ps 1.2 lc rgb 'black' title 'direction change',"
     << " NaN with boxes fc rgb '#fdae6b' title 'parked cars', NaN with boxes fc rgb '#9ecae1' title 'car when parked'\n";
  const fs::path gpf = dir / (stem + ".gp");
  tracks::write_file_atomic(gpf, gp.str());
  run_gnuplot(gpf, png);
}

}  // namespace auriga::sim
