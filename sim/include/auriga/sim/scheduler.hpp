// Fixed-step time: one integer tick at the physics rate, periodic things at integer
// divisors of it, latencies as whole ticks, and a delivery queue for delayed samples.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace auriga::sim {

/// Integer simulation time. `t = tick / physics_rate_hz`, never a running float sum.
class Scheduler {
 public:
  /// Throws std::invalid_argument when the rate is not in 1..100000 Hz.
  explicit Scheduler(int physics_rate_hz = 500);

  int physics_rate_hz() const { return rate_hz_; }
  double dt() const { return 1.0 / static_cast<double>(rate_hz_); }
  std::int64_t tick() const { return tick_; }
  /// Seconds at the current tick.
  double t() const { return time_of(tick_); }
  /// Seconds at any tick.
  double time_of(std::int64_t tick) const {
    return static_cast<double>(tick) / static_cast<double>(rate_hz_);
  }

  /// Physics ticks per period of a rate that divides the physics rate (asserted).
  std::int64_t period_ticks(int rate_hz) const;
  /// True on the ticks where a periodic thing of `rate_hz` runs (tick 0 included).
  bool due(int rate_hz) const { return tick_ % period_ticks(rate_hz) == 0; }
  /// A latency in whole ticks (rounded to the nearest tick, never negative).
  std::int64_t latency_ticks(double latency_s) const;

  void advance() { ++tick_; }

 private:
  int rate_hz_ = 500;
  std::int64_t tick_ = 0;
};

/// Throws std::invalid_argument unless `rate_hz` is positive and divides the physics rate:
/// "sensors.imu.rate_hz = 7: must divide the physics rate 500 Hz".
void check_rate_divides(std::string_view field, int rate_hz, int physics_rate_hz);

/// Throws std::invalid_argument unless the physics rate is within 1..100000 Hz.
void check_physics_rate(std::string_view field, int physics_rate_hz);

/// Samples taken at one tick and delivered at a later one, in order.
template <class T>
class DelayQueue {
 public:
  /// Queues `sample` for delivery at `deliver_tick`; ticks must not decrease between pushes
  /// (a sensor's latency is constant), so the queue stays sorted.
  void push(std::int64_t deliver_tick, T sample) { queue_.emplace_back(deliver_tick, std::move(sample)); }
  /// Moves every sample due at or before `tick` to `out` (appended, oldest first).
  void pop_due(std::int64_t tick, std::vector<T>& out) {
    while (!queue_.empty() && queue_.front().first <= tick) {
      out.push_back(std::move(queue_.front().second));
      queue_.pop_front();
    }
  }
  std::size_t size() const { return queue_.size(); }
  void clear() { queue_.clear(); }

 private:
  std::deque<std::pair<std::int64_t, T>> queue_;
};

/// A seed for one random stream (one consumer) derived from the scenario seed;
/// distinct streams give statistically independent generators (splitmix64 mixing).
std::uint64_t derive_seed(std::uint64_t scenario_seed, std::uint64_t stream);

}  // namespace auriga::sim
