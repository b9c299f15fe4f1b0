// Validation helpers of the stack: "key = value: rule" messages for std::invalid_argument.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace auriga::stack::detail {

template <class T>
[[noreturn]] inline void fail(const std::string& key, const T& value, const std::string& rule) {
  std::ostringstream ss;
  ss << key << " = " << value << ": " << rule;
  throw std::invalid_argument(ss.str());
}

inline void check_range(const std::string& key, double v, double lo, double hi) {
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream rule;
    rule << "must be within [" << lo << ", " << hi << "]";
    fail(key, v, rule.str());
  }
}

inline void check_int(const std::string& key, long long v, long long lo, long long hi) {
  if (v < lo || v > hi) {
    std::ostringstream rule;
    rule << "must be within [" << lo << ", " << hi << "]";
    fail(key, v, rule.str());
  }
}

}  // namespace auriga::stack::detail
