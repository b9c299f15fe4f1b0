// FNV-1a over the bytes of plain values, for determinism checks.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace auriga::sim::detail {

inline constexpr std::uint64_t kHashSeed = 1469598103934665603ull;

template <class T>
std::uint64_t hash_value(std::uint64_t h, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  for (unsigned char b : bytes) {
    h ^= b;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace auriga::sim::detail
