#include "auriga/sim/scheduler.hpp"

#include <cassert>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace auriga::sim {

Scheduler::Scheduler(int physics_rate_hz) : rate_hz_(physics_rate_hz) {
  check_physics_rate("physics_rate_hz", physics_rate_hz);
}

std::int64_t Scheduler::period_ticks(int rate_hz) const {
  assert(rate_hz > 0 && rate_hz_ % rate_hz == 0);
  return rate_hz_ / rate_hz;
}

std::int64_t Scheduler::latency_ticks(double latency_s) const {
  if (!(latency_s > 0.0)) return 0;
  return static_cast<std::int64_t>(std::llround(latency_s * static_cast<double>(rate_hz_)));
}

void check_physics_rate(std::string_view field, int physics_rate_hz) {
  if (physics_rate_hz < 1 || physics_rate_hz > 100000) {
    std::ostringstream os;
    os << field << " = " << physics_rate_hz << ": must be within [1, 100000] Hz";
    throw std::invalid_argument(os.str());
  }
}

void check_rate_divides(std::string_view field, int rate_hz, int physics_rate_hz) {
  std::ostringstream os;
  if (rate_hz <= 0) {
    os << field << " = " << rate_hz << ": must be > 0";
    throw std::invalid_argument(os.str());
  }
  if (physics_rate_hz % rate_hz != 0) {
    os << field << " = " << rate_hz << ": must divide the physics rate " << physics_rate_hz << " Hz";
    throw std::invalid_argument(os.str());
  }
}

namespace {
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
}  // namespace

std::uint64_t derive_seed(std::uint64_t scenario_seed, std::uint64_t stream) {
  return splitmix64(splitmix64(scenario_seed) ^ splitmix64(stream * 0xD1B54A32D192ED03ull + 1));
}

}  // namespace auriga::sim
