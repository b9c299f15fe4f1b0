// A kinematic world for the parking sequence, shared by tests/stack/parking_test.cpp and the
// benchmark: a bicycle model with first-order speed and steering lags, range sensors cast
// against box-shaped parked cars, and the truth's collision and clearance.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "auriga/stack/parking.hpp"

namespace auriga::stack {

inline ParkingConfig parking_world_config() { return ParkingConfig{.enabled = true}; }

struct Box {
  double x, y, yaw, l, w;
};

struct KinematicWorld {
  ParkingConfig c = parking_world_config();
  double x = 0.0, y = 0.0, yaw = 0.0, v = 0.0, steer = 0.0, dist = 0.0, t = 0.0;
  std::vector<Box> cars;
  std::mt19937_64 rng{7};
  Command last;
  // the side sensor stuck at "no echo" while it is between these x (a fault)
  double side_no_echo_from = 1e9, side_no_echo_to = -1e9;
  // ... stuck on one echo of this range (m) between these x
  double side_held_m = 0.0, side_held_from = 1e9, side_held_to = -1e9;

  // distance along the ray to the nearest box side, if within 4 m
  std::optional<double> cast(double ox, double oy, double a) const {
    std::optional<double> best;
    const double dx = std::cos(a), dy = std::sin(a);
    for (const Box& b : cars) {
      const double cb = std::cos(b.yaw), sb = std::sin(b.yaw);
      const double px = cb * (ox - b.x) + sb * (oy - b.y), py = -sb * (ox - b.x) + cb * (oy - b.y);
      const double qx = cb * dx + sb * dy, qy = -sb * dx + cb * dy;
      double t0 = -1e9, t1 = 1e9;
      auto slab = [&](double p, double q, double h) {
        if (std::abs(q) < 1e-12) {
          if (std::abs(p) > h) t0 = 1e9;
          return;
        }
        double a1 = (-h - p) / q, a2 = (h - p) / q;
        if (a1 > a2) std::swap(a1, a2);
        t0 = std::max(t0, a1);
        t1 = std::min(t1, a2);
      };
      slab(px, qx, 0.5 * b.l);
      slab(py, qy, 0.5 * b.w);
      if (t0 <= t1 && t0 > 0.0 && t0 < 4.0 && (!best || t0 < *best)) best = t0;
    }
    return best;
  }
  RangeSample range(int sensor, double mx, double my, double myaw) {
    std::optional<double> best;
    for (int i = 0; i < 5; ++i) {
      const double a = yaw + myaw - 0.5 * c.side_fov_rad + c.side_fov_rad * i / 4.0;
      const auto d = cast(x + std::cos(yaw) * mx - std::sin(yaw) * my, y + std::sin(yaw) * mx + std::cos(yaw) * my, a);
      if (d && (!best || *d < *best)) best = d;
    }
    std::normal_distribution<double> n(0.0, 0.003);
    RangeSample s{.stamp_s = t, .sensor = sensor, .range_m = best ? *best + n(rng) : 8.191, .valid = bool(best)};
    return s;
  }
  bool collides() const {
    // car outline corners inside a box, or a box corner inside the car
    const double xs[2] = {-c.rear_overhang_m, c.front_overhang_m}, ys[2] = {-0.095, 0.095};
    for (const Box& b : cars) {
      const double cb = std::cos(b.yaw), sb = std::sin(b.yaw);
      for (double u : xs)
        for (double w : ys) {
          const double px = x + std::cos(yaw) * u - std::sin(yaw) * w - b.x, py = y + std::sin(yaw) * u + std::cos(yaw) * w - b.y;
          if (std::abs(cb * px + sb * py) < 0.5 * b.l && std::abs(-sb * px + cb * py) < 0.5 * b.w) return true;
        }
      for (double su : {-0.5, 0.5})
        for (double sw : {-0.5, 0.5}) {
          const double px = b.x + cb * su * b.l - sb * sw * b.w - x, py = b.y + sb * su * b.l + cb * sw * b.w - y;
          const double u = std::cos(yaw) * px + std::sin(yaw) * py, w = -std::sin(yaw) * px + std::cos(yaw) * py;
          if (u > xs[0] && u < xs[1] && std::abs(w) < 0.095) return true;
        }
    }
    return false;
  }
  // the least distance between the car's outline and a parked car (0 when they touch)
  double clearance() const {
    if (collides()) return 0.0;
    auto outline = [](double ox, double oy, double oyaw, double u0, double u1, double hw) {
      std::array<std::array<double, 2>, 4> p;
      const double us[4] = {u0, u1, u1, u0}, vs[4] = {-hw, -hw, hw, hw};
      for (int i = 0; i < 4; ++i)
        p[i] = {ox + std::cos(oyaw) * us[i] - std::sin(oyaw) * vs[i], oy + std::sin(oyaw) * us[i] + std::cos(oyaw) * vs[i]};
      return p;
    };
    auto seg = [](const std::array<double, 2>& q, const std::array<double, 2>& a, const std::array<double, 2>& b) {
      const double dx = b[0] - a[0], dy = b[1] - a[1];
      const double f = std::clamp(((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
      return std::hypot(q[0] - a[0] - f * dx, q[1] - a[1] - f * dy);
    };
    const auto me = outline(x, y, yaw, -c.rear_overhang_m, c.front_overhang_m, 0.095);
    double d = 1e9;
    for (const Box& b : cars) {
      const auto o = outline(b.x, b.y, b.yaw, -0.5 * b.l, 0.5 * b.l, 0.5 * b.w);
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          d = std::min(d, seg(me[i], o[j], o[(j + 1) % 4]));
          d = std::min(d, seg(o[i], me[j], me[(j + 1) % 4]));
        }
    }
    return d;
  }
  void physics(const Command& cmd, double dt) {
    steer += std::clamp(cmd.steer_rad - steer, -10.0 * dt, 10.0 * dt);
    v += (cmd.speed_mps - v) * (1.0 - std::exp(-dt / 0.08));
    const double ds = v * dt;
    yaw += ds * std::tan(steer) / c.wheelbase_m;
    x += ds * std::cos(yaw);
    y += ds * std::sin(yaw);
    dist += ds;
    t += dt;
  }
};


/// A row of cars 0.40 x 0.19 m, 0.37 m right of the lane, with their rear ends at these x.
inline std::vector<Box> row(std::initializer_list<double> rear_ends) {
  std::vector<Box> v;
  for (double a : rear_ends) v.push_back({a + 0.20, -0.37, 0.0, 0.40, 0.19});
  return v;
}

}  // namespace auriga::stack
