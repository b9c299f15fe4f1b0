// Config validation messages: "section.field = value: rule".
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace auriga::render::detail {

template <class T>
[[noreturn]] void fail(const std::string& section, const std::string& field, const T& value,
                       const std::string& rule) {
  std::ostringstream s;
  s << section << "." << field << " = " << value << ": " << rule;
  throw std::invalid_argument(s.str());
}

inline void check_range(const std::string& section, const std::string& field, double v, double lo,
                        double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream r;
    r << "must be in [" << lo << ", " << hi << "]";
    fail(section, field, v, r.str());
  }
}

template <std::size_t N>
void check_range(const std::string& section, const std::string& field,
                 const std::array<double, N>& v, double lo, double hi) {
  for (std::size_t i = 0; i < N; ++i)
    check_range(section, field + "[" + std::to_string(i) + "]", v[i], lo, hi);
}

}  // namespace auriga::render::detail
