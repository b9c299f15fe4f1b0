// The fields() visitors of tracks' own config structs (features.hpp) over yaml-cpp, for road
// files: a strict reader (unknown keys, types and ranges are errors naming file:line:column and
// the key path) and a writer (every field, shortest round-trip doubles). The scenario loader has
// its own (sim/archive.hpp); these two keep tracks free of sim.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace auriga::tracks::detail {

template <class T> struct is_vector : std::false_type {};
template <class T> struct is_vector<std::vector<T>> : std::true_type {};
template <class T> struct is_array : std::false_type {};
template <class T, std::size_t N> struct is_array<std::array<T, N>> : std::true_type {};

inline std::string shortest(double v) {
  char buf[40];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

/// Throws `Error(message)` with "source:line:column: path: what".
template <class Error>
class FieldReader {
 public:
  FieldReader(YAML::Node node, const std::string& source, std::string path)
      : node_(std::move(node)), source_(source), path_(std::move(path)) {}

  template <class T>
  static void read_struct(const YAML::Node& node, const std::string& source, const std::string& path, T& value) {
    if (!node.IsMap()) fail(node, source, path, "expected a map of keys");
    FieldReader r(node, source, path);
    fields(r, value);
    r.reject_unknown();
  }

  template <class T>
  void operator()(const char* name, T& member, const char*, double lo, double hi, const char*) {
    seen_.insert(name);
    const YAML::Node child = node_[name];
    if (!child) return;
    const std::string path = join(name);
    if constexpr (is_array<T>::value) {
      if (!child.IsSequence() || child.size() != member.size())
        fail(child, source_, path, "expected a list of " + std::to_string(member.size()) + " numbers");
      for (std::size_t i = 0; i < member.size(); ++i)
        scalar(child[i], path + "[" + std::to_string(i) + "]", member[i], lo, hi);
    } else {
      scalar(child, path, member, lo, hi);
    }
  }
  template <class T>
  void operator()(const char* name, T& member, const char*) {
    seen_.insert(name);
    const YAML::Node child = node_[name];
    if (!child) return;
    const std::string path = join(name);
    if constexpr (is_vector<T>::value) {
      if (!child.IsSequence()) fail(child, source_, path, "expected a list");
      member.assign(child.size(), typename T::value_type{});
      for (std::size_t i = 0; i < child.size(); ++i)
        read_struct(child[i], source_, path + "[" + std::to_string(i) + "]", member[i]);
    } else {
      read_struct(child, source_, path, member);
    }
  }
  template <class E>
  void choice(const char* name, E& member, std::initializer_list<std::pair<const char*, E>> options, const char*) {
    seen_.insert(name);
    const YAML::Node child = node_[name];
    if (!child) return;
    std::string known;
    for (const auto& [text, value] : options) {
      if (child.IsScalar() && child.Scalar() == text) {
        member = value;
        return;
      }
      known += (known.empty() ? "" : ", ") + std::string(text);
    }
    fail(child, source_, join(name), "expected one of {" + known + "}");
  }

  [[noreturn]] static void fail(const YAML::Node& n, const std::string& source, const std::string& path,
                                const std::string& what) {
    const YAML::Mark m = n.Mark();
    std::ostringstream os;
    os << source << ":" << (m.line >= 0 ? m.line + 1 : 1) << ":" << (m.column >= 0 ? m.column + 1 : 1) << ": " << path
       << ": " << what;
    throw Error(os.str());
  }

 private:
  std::string join(const char* name) const { return path_.empty() ? name : path_ + "." + name; }

  template <class T>
  void scalar(const YAML::Node& n, const std::string& path, T& out, double lo, double hi) {
    if (!n.IsScalar()) fail(n, source_, path, "expected a scalar");
    const std::string& t = n.Scalar();
    if constexpr (std::is_same_v<T, bool>) {
      if (t == "true") out = true;
      else if (t == "false") out = false;
      else fail(n, source_, path, "expected true or false, got '" + t + "'");
    } else if constexpr (std::is_floating_point_v<T>) {
      double v = 0.0;
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v))
        fail(n, source_, path, "expected a number, got '" + t + "'");
      if (v < lo || v > hi)
        fail(n, source_, path, "expected a number in [" + shortest(lo) + ", " + shortest(hi) + "], got " + t);
      out = v;
    } else {
      long long v = 0;
      const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
      if (ec != std::errc() || end != t.data() + t.size()) fail(n, source_, path, "expected an integer, got '" + t + "'");
      if (static_cast<double>(v) < lo || static_cast<double>(v) > hi || (std::is_unsigned_v<T> && v < 0))
        fail(n, source_, path, "expected an integer in [" + shortest(lo) + ", " + shortest(hi) + "], got " + t);
      out = static_cast<T>(v);
    }
  }
  void reject_unknown() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();
      if (!seen_.count(key)) {
        std::string known;
        for (const auto& k : seen_) known += (known.empty() ? "" : ", ") + k;
        fail(kv.first, source_, join(key.c_str()), "unknown key (known keys here: " + known + ")");
      }
    }
  }

  YAML::Node node_;
  const std::string& source_;
  std::string path_;
  std::set<std::string> seen_;
};

/// Writes every field in field order.
class FieldWriter {
 public:
  explicit FieldWriter(YAML::Emitter& out) : out_(out) {}
  template <class T>
  void write_struct(const T& value) {
    out_ << YAML::BeginMap;
    fields(*this, const_cast<T&>(value));
    out_ << YAML::EndMap;
  }
  template <class T>
  void operator()(const char* name, T& member, const char*, double, double, const char*) {
    out_ << YAML::Key << name << YAML::Value;
    if constexpr (is_array<T>::value) {
      out_ << YAML::Flow << YAML::BeginSeq;
      for (const auto& v : member) scalar(v);
      out_ << YAML::EndSeq;
    } else {
      scalar(member);
    }
  }
  template <class T>
  void operator()(const char* name, T& member, const char*) {
    out_ << YAML::Key << name << YAML::Value;
    if constexpr (is_vector<T>::value) {
      if (member.empty()) {
        out_ << YAML::Flow << YAML::BeginSeq << YAML::EndSeq;
        return;
      }
      out_ << YAML::BeginSeq;
      for (auto& v : member) write_struct(v);
      out_ << YAML::EndSeq;
    } else {
      write_struct(member);
    }
  }
  template <class E>
  void choice(const char* name, E& member, std::initializer_list<std::pair<const char*, E>> options, const char*) {
    for (const auto& [text, value] : options)
      if (value == member) {
        out_ << YAML::Key << name << YAML::Value << text;
        return;
      }
  }

 private:
  template <class T>
  void scalar(const T& v) {
    if constexpr (std::is_same_v<T, bool>) out_ << (v ? "true" : "false");
    else if constexpr (std::is_floating_point_v<T>) out_ << shortest(v);
    else out_ << std::to_string(v);
  }
  YAML::Emitter& out_;
};

}  // namespace auriga::tracks::detail
