// One field list drives load, save, overrides and the reference doc.
//
// Every config struct of every module has, next to it, a free function template
//     template <class Ar> void fields(Ar& ar, Config& c);
// that names each member once:
//     ar("wheelbase_m", c.wheelbase_m, "m", 0.05, 2.0, "front to rear axle");  // number
//     ar("name", c.name, "doc");                                               // string / struct / list
//     ar.choice("style", c.style, {{"solid", Style::Solid}}, "doc");           // enum
// The archives here implement `Ar` over yaml-cpp: YamlReader (load with precise errors,
// unknown keys rejected), YamlWriter (every field, shortest round-trip numbers), DocWriter (the
// key reference, docs/scenarios.md). They live in tracks/, the lowest module with YAML files
// (road files); sim/archive.hpp gives them the scenario's error type.
#pragma once

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace auriga::tracks {

namespace detail {

template <class T>
struct is_std_vector : std::false_type {};
template <class T, class A>
struct is_std_vector<std::vector<T, A>> : std::true_type {};

template <class T>
struct is_std_array : std::false_type {};
template <class T, std::size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};

/// Shortest text that parses back to exactly the same double.
inline std::string format_double(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, end);
  // keep it a float in YAML's eyes
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

inline std::string join_path(const std::string& base, const std::string& key) {
  return base.empty() ? key : base + "." + key;
}

inline std::string range_text(double lo, double hi) {
  std::ostringstream ss;
  ss << "[" << format_double(lo) << ", " << format_double(hi) << "]";
  return ss.str();
}

}  // namespace detail

/// Where a key path came from when it is not in the file (a --set override).
using OverrideSources = std::map<std::string, std::string>;

/// Reads a config struct from a YAML map node. Keys that are absent keep their defaults;
/// keys the struct does not name are errors; every error names file:line:column, the key
/// path and the rule, thrown as `Error(message)` (the scenario's or the road file's error).
template <class Error>
class YamlReader {
 public:
  YamlReader(YAML::Node node, std::string file, std::string path = {},
             const OverrideSources* overrides = nullptr)
      : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)),
        overrides_(overrides) {}

  /// Reads `value` as the whole document (a struct with fields()).
  template <class T>
  static void read(const YAML::Node& root, const std::string& file, T& value,
                   const OverrideSources* overrides = nullptr) {
    YamlReader r(root, file, {}, overrides);
    r.read_struct(root, {}, value);
  }

  /// Reads `value` from `node`, the map at key path `path` of `file`.
  template <class T>
  static void read_at(const YAML::Node& node, const std::string& file, const std::string& path, T& value) {
    YamlReader r(node, file, path);
    r.read_struct(node, path, value);
  }

  // numbers, bools and numeric arrays
  template <class T>
  void operator()(const char* name, T& member, const char* /*unit*/, double lo, double hi,
                  const char* /*doc*/) {
    seen_.insert(name);
    YAML::Node child = node_[name];
    if (!child) return;
    const std::string path = detail::join_path(path_, name);
    if constexpr (detail::is_std_vector<T>::value || detail::is_std_array<T>::value) {
      if (!child.IsSequence()) fail(child, path, "expected a list of numbers");
      if constexpr (detail::is_std_array<T>::value) {
        if (child.size() != member.size())
          fail(child, path, "expected a list of " + std::to_string(member.size()) + " numbers, got " +
                                std::to_string(child.size()));
      } else {
        member.resize(child.size());
      }
      for (std::size_t i = 0; i < child.size(); ++i)
        read_scalar(child[i], path + "[" + std::to_string(i) + "]", member[i], lo, hi);
    } else {
      read_scalar(child, path, member, lo, hi);
    }
  }

  // strings, nested structs and lists of structs
  template <class T>
  void operator()(const char* name, T& member, const char* /*doc*/) {
    seen_.insert(name);
    YAML::Node child = node_[name];
    if (!child) return;
    const std::string path = detail::join_path(path_, name);
    if constexpr (std::is_same_v<T, std::string>) {
      if (!child.IsScalar()) fail(child, path, "expected a string");
      member = child.Scalar();
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      if (!child.IsSequence()) fail(child, path, "expected a list of strings");
      member.clear();
      for (std::size_t i = 0; i < child.size(); ++i) {
        if (!child[i].IsScalar()) fail(child[i], path + "[" + std::to_string(i) + "]", "expected a string");
        member.push_back(child[i].Scalar());
      }
    } else if constexpr (detail::is_std_vector<T>::value) {
      if (!child.IsSequence()) fail(child, path, "expected a list");
      member.clear();
      member.resize(child.size());
      for (std::size_t i = 0; i < child.size(); ++i)
        read_struct(child[i], path + "[" + std::to_string(i) + "]", member[i]);
    } else {
      read_struct(child, path, member);
    }
  }

  template <class E>
  void choice(const char* name, E& member, std::initializer_list<std::pair<const char*, E>> options,
              const char* /*doc*/) {
    seen_.insert(name);
    YAML::Node child = node_[name];
    if (!child) return;
    const std::string path = detail::join_path(path_, name);
    std::string known;
    for (const auto& [text, value] : options) {
      if (child.IsScalar() && child.Scalar() == text) {
        member = value;
        return;
      }
      known += known.empty() ? "" : ", ";
      known += text;
    }
    fail(child, path, "expected one of {" + known + "}, got " + describe(child));
  }

 private:
  template <class T>
  void read_struct(const YAML::Node& node, const std::string& path, T& value) {
    if (!node.IsMap()) fail(node, path.empty() ? std::string("<document>") : path, "expected a map of keys");
    YamlReader sub(node, file_, path, overrides_);
    fields(sub, value);
    sub.reject_unknown();
  }

  template <class T>
  void read_scalar(const YAML::Node& node, const std::string& path, T& out, double lo, double hi) {
    if (!node.IsScalar()) fail(node, path, "expected a scalar, got a " + kind(node));
    const std::string& text = node.Scalar();
    if constexpr (std::is_same_v<T, bool>) {
      if (text == "true" || text == "True" || text == "yes" || text == "on") {
        out = true;
      } else if (text == "false" || text == "False" || text == "no" || text == "off") {
        out = false;
      } else {
        fail(node, path, "expected true or false, got \"" + text + "\"");
      }
    } else if constexpr (std::is_floating_point_v<T>) {
      double v = 0.0;
      if (text == ".nan" || text == ".inf" || text == "-.inf") {
        fail(node, path, "expected a finite number, got \"" + text + "\"");
      }
      auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
        fail(node, path, "expected a number, got \"" + text + "\"");
      if (v < lo || v > hi)
        fail(node, path, "expected a number in " + detail::range_text(lo, hi) + ", got " + text);
      out = static_cast<T>(v);
    } else {
      static_assert(std::is_integral_v<T>, "unsupported field type");
      long long v = 0;
      auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (ec != std::errc() || end != text.data() + text.size())
        fail(node, path, "expected an integer, got \"" + text + "\"");
      if (static_cast<double>(v) < lo || static_cast<double>(v) > hi)
        fail(node, path, "expected an integer in " + detail::range_text(lo, hi) + ", got " + text);
      if constexpr (std::is_unsigned_v<T>) {
        if (v < 0) fail(node, path, "expected a non-negative integer, got " + text);
      }
      out = static_cast<T>(v);
    }
  }

  void reject_unknown() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
      if (!seen_.count(key)) {
        std::string known;
        for (const auto& k : seen_) known += (known.empty() ? "" : ", ") + k;
        fail(kv.first, detail::join_path(path_, key), "unknown key (known keys here: " + known + ")");
      }
    }
  }

  static std::string kind(const YAML::Node& n) {
    if (n.IsMap()) return "map";
    if (n.IsSequence()) return "list";
    if (n.IsNull()) return "null";
    return "scalar";
  }
  static std::string describe(const YAML::Node& n) {
    return n.IsScalar() ? "\"" + n.Scalar() + "\"" : "a " + kind(n);
  }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& what) const {
    std::ostringstream ss;
    if (overrides_) {
      // an override's path, or any path below one, is reported as the --set that made it (the
      // most specific one: a map created by one override may hold keys set by another)
      const std::string* found = nullptr;
      std::size_t found_length = 0;
      for (const auto& [p, source] : *overrides_) {
        if ((path == p || path.rfind(p + ".", 0) == 0 || path.rfind(p + "[", 0) == 0) &&
            (!found || p.size() > found_length)) {
          found = &source;
          found_length = p.size();
        }
      }
      if (found) {
        ss << *found << ": " << path << ": " << what;
        throw Error(ss.str());
      }
    }
    const YAML::Mark m = node.Mark();
    ss << file_;
    if (m.line >= 0) ss << ":" << m.line + 1 << ":" << m.column + 1;
    ss << ": " << path << ": " << what;
    throw Error(ss.str());
  }

  YAML::Node node_;
  std::string file_;
  std::string path_;
  const OverrideSources* overrides_;
  std::set<std::string> seen_;
};

/// Writes every field of a config struct (defaults included) as YAML, in field order.
class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter& out) : out_(out) {}

  template <class T>
  static std::string write(const T& value) {
    YAML::Emitter out;
    out.SetIndent(2);
    YamlWriter w(out);
    w.write_struct(value);
    return std::string(out.c_str()) + "\n";
  }

  template <class T>
  void operator()(const char* name, T& member, const char*, double, double, const char*) {
    out_ << YAML::Key << name << YAML::Value;
    if constexpr (detail::is_std_vector<T>::value || detail::is_std_array<T>::value) {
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
    if constexpr (std::is_same_v<T, std::string>) {
      out_ << YAML::DoubleQuoted << member;
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      out_ << YAML::Flow << YAML::BeginSeq;
      for (const auto& v : member) out_ << YAML::DoubleQuoted << v;
      out_ << YAML::EndSeq;
    } else if constexpr (detail::is_std_vector<T>::value) {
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
  void choice(const char* name, E& member, std::initializer_list<std::pair<const char*, E>> options,
              const char*) {
    for (const auto& [text, value] : options) {
      if (value == member) {
        out_ << YAML::Key << name << YAML::Value << text;
        return;
      }
    }
    throw std::logic_error(std::string("enum value without a name for key ") + name);
  }

 private:
  template <class T>
  void write_struct(const T& value) {
    out_ << YAML::BeginMap;
    fields(*this, const_cast<T&>(value));
    out_ << YAML::EndMap;
  }
  template <class T>
  void scalar(const T& v) {
    if constexpr (std::is_same_v<T, bool>) {
      out_ << (v ? "true" : "false");
    } else if constexpr (std::is_floating_point_v<T>) {
      out_ << detail::format_double(static_cast<double>(v));
    } else {
      out_ << std::to_string(v);
    }
  }
  YAML::Emitter& out_;
};

/// One row of the key reference.
struct FieldDoc {
  std::string path;      // full key path ("vehicle.wheelbase_m"; lists as "props[]")
  std::string type;      // number, integer, bool, string, list of numbers, one of {...}, map, list
  std::string unit;
  std::string default_value;
  std::string range;
  std::string doc;
};

/// Collects the reference of every key (path, type, unit, default, range, doc).
class DocWriter {
 public:
  template <class T>
  static std::vector<FieldDoc> collect(const T& defaults) {
    DocWriter w;
    fields(w, const_cast<T&>(defaults));
    return w.rows_;
  }

  template <class T>
  void operator()(const char* name, T& member, const char* unit, double lo, double hi, const char* doc) {
    FieldDoc row{path(name), {}, unit, {}, {}, doc};
    if constexpr (detail::is_std_vector<T>::value || detail::is_std_array<T>::value) {
      row.type = "list of numbers";
      std::string d = "[";
      for (std::size_t i = 0; i < member.size(); ++i) d += (i ? ", " : "") + number(member[i]);
      row.default_value = d + "]";
      row.range = detail::range_text(lo, hi);
    } else if constexpr (std::is_same_v<T, bool>) {
      row.type = "bool";
      row.default_value = member ? "true" : "false";
    } else {
      row.type = std::is_integral_v<T> ? "integer" : "number";
      row.default_value = number(member);
      row.range = detail::range_text(lo, hi);
    }
    rows_.push_back(std::move(row));
  }

  template <class T>
  void operator()(const char* name, T& member, const char* doc) {
    if constexpr (std::is_same_v<T, std::string>) {
      rows_.push_back({path(name), "string", "", "\"" + member + "\"", "", doc});
    } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
      std::string d = "[";
      for (std::size_t i = 0; i < member.size(); ++i) d += (i ? ", \"" : "\"") + member[i] + "\"";
      rows_.push_back({path(name), "list of strings", "", d + "]", "", doc});
    } else if constexpr (detail::is_std_vector<T>::value) {
      rows_.push_back({path(name), "list", "", member.empty() ? "[]" : "(see file)", "", doc});
      typename T::value_type element{};
      DocWriter sub;
      sub.prefix_ = path(name) + "[]";
      fields(sub, element);
      rows_.insert(rows_.end(), sub.rows_.begin(), sub.rows_.end());
    } else {
      rows_.push_back({path(name), "map", "", "", "", doc});
      DocWriter sub;
      sub.prefix_ = path(name);
      fields(sub, member);
      rows_.insert(rows_.end(), sub.rows_.begin(), sub.rows_.end());
    }
  }

  template <class E>
  void choice(const char* name, E& member, std::initializer_list<std::pair<const char*, E>> options,
              const char* doc) {
    std::string known, current;
    for (const auto& [text, value] : options) {
      known += (known.empty() ? "" : ", ") + std::string(text);
      if (value == member) current = text;
    }
    rows_.push_back({path(name), "one of {" + known + "}", "", current, "", doc});
  }

 private:
  std::string path(const char* name) const { return detail::join_path(prefix_, name); }
  template <class T>
  static std::string number(T v) {
    if constexpr (std::is_floating_point_v<T>) return detail::format_double(static_cast<double>(v));
    else return std::to_string(v);
  }
  std::string prefix_;
  std::vector<FieldDoc> rows_;
};

}  // namespace auriga::tracks
