// Shared helpers of the validate() functions: "section.field = value: rule".
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace auriga::sim::detail {

template <class T>
[[noreturn]] void fail(std::string_view section, std::string_view field, const T& value,
                       std::string_view rule) {
  std::ostringstream os;
  os << section << '.' << field << " = " << value << ": " << rule;
  throw std::invalid_argument(os.str());
}

template <class T>
std::string num(const T& v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

template <class T>
void require_gt(std::string_view section, std::string_view field, const T& value, const T& bound) {
  if (!(value > bound)) fail(section, field, value, "must be > " + num(bound));
}

template <class T>
void require_ge(std::string_view section, std::string_view field, const T& value, const T& bound) {
  if (!(value >= bound)) fail(section, field, value, "must be >= " + num(bound));
}

template <class T>
void require_le(std::string_view section, std::string_view field, const T& value, const T& bound) {
  if (!(value <= bound)) fail(section, field, value, "must be <= " + num(bound));
}

template <class T>
void require_in(std::string_view section, std::string_view field, const T& value, const T& lo,
                const T& hi) {
  if (!(value >= lo && value <= hi))
    fail(section, field, value, "must be within [" + num(lo) + ", " + num(hi) + "]");
}

inline std::string join(std::string_view a, std::string_view b) {
  std::string s(a);
  s += '.';
  s += b;
  return s;
}

}  // namespace auriga::sim::detail
