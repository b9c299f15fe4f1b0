// fields() and validate() of every lane-perception config: every default lies within the declared
// range and passes validate(), names are unique, and a value outside a declared range is rejected.
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "auriga/stack/calibration.hpp"
#include "auriga/stack/debug_view.hpp"
#include "auriga/stack/lane.hpp"

namespace auriga::stack {
namespace {

// an archive that checks what it visits, standing in for the scenario loader's
struct CheckArchive {
  std::string path;
  std::vector<std::string> errors;
  std::set<std::string> names;
  int numbers = 0;

  void seen(const std::string& name) {
    if (!names.insert(path + name).second) errors.push_back("duplicate " + path + name);
    if (name.empty()) errors.push_back("empty name under " + path);
  }
  template <class T>
  void number(const std::string& name, T v, double lo, double hi) {
    ++numbers;
    if (lo > hi) errors.push_back(path + name + ": min > max");
    if (static_cast<double>(v) < lo || static_cast<double>(v) > hi)
      errors.push_back(path + name + " default " + std::to_string(static_cast<double>(v)) + " outside range");
  }
  void operator()(const std::string& name, double& v, const char*, double lo, double hi, const char*) { seen(name); number(name, v, lo, hi); }
  void operator()(const std::string& name, int& v, const char*, double lo, double hi, const char*) { seen(name); number(name, v, lo, hi); }
  void operator()(const std::string& name, bool&, const char*, double lo, double hi, const char*) {
    seen(name);
    if (lo != 0 || hi != 1) errors.push_back(path + name + ": bool range must be 0..1");
  }
  void operator()(const std::string& name, std::vector<double>& v, const char*, double lo, double hi, const char*) {
    seen(name);
    for (double x : v) number(name, x, lo, hi);
  }
  void operator()(const std::string& name, std::string&, const char*) { seen(name); }
  template <class S>
  void operator()(const std::string& name, S& nested, const char*) {
    seen(name);
    const std::string saved = path;
    path += name + ".";
    fields(*this, nested);
    path = saved;
  }
  template <class E>
  void choice(const std::string& name, E& value, std::initializer_list<std::pair<const char*, E>> options, const char*) {
    seen(name);
    bool found = false;
    std::set<std::string> labels;
    for (const auto& [label, v] : options) {
      found = found || v == value;
      if (!labels.insert(label).second) errors.push_back(path + name + ": duplicate label " + label);
    }
    if (!found) errors.push_back(path + name + ": default not among the choices");
  }
};

template <class C>
CheckArchive check(C c) {
  CheckArchive ar;
  fields(ar, c);
  return ar;
}

TEST(LaneConfig, FieldsCoverEveryConfigWithinTheirRanges) {
  const CheckArchive a = check(LanePipelineConfig{});
  for (const auto& e : a.errors) ADD_FAILURE() << e;
  EXPECT_GT(a.numbers, 40);
  EXPECT_TRUE(a.names.count("preprocess.camera.mount.pitch_rad"));
  EXPECT_TRUE(a.names.count("ribbon.ribbon_ahead_m"));
  EXPECT_TRUE(a.names.count("tracker"));
  EXPECT_TRUE(check(CalibrationConfig{}).errors.empty());
  EXPECT_TRUE(check(DebugViewConfig{}).errors.empty());
}

TEST(LaneConfig, DefaultsValidate) {
  EXPECT_NO_THROW(validate(LanePipelineConfig{}));
  EXPECT_NO_THROW(validate(CalibrationConfig{}));
  EXPECT_NO_THROW(validate(DebugViewConfig{}));
}

// every number just outside its declared range is rejected by validate()
struct OutOfRangeArchive {
  LanePipelineConfig* root = nullptr;
  std::vector<std::string> accepted;
  std::string path;
  template <class T>
  void probe(const std::string& name, T& v, double lo, double hi) {
    const T saved = v;
    for (double bad : {lo - std::max(1.0, std::abs(lo)), hi + std::max(1.0, std::abs(hi))}) {
      if constexpr (std::is_integral_v<T>) v = static_cast<T>(bad);
      else v = bad;
      try {
        validate(*root);
        accepted.push_back(path + name + " = " + std::to_string(bad));
      } catch (const std::invalid_argument&) {
      }
    }
    v = saved;
  }
  void operator()(const std::string& n, double& v, const char*, double lo, double hi, const char*) { probe(n, v, lo, hi); }
  void operator()(const std::string& n, int& v, const char*, double lo, double hi, const char*) { probe(n, v, lo, hi); }
  void operator()(const std::string&, bool&, const char*, double, double, const char*) {}
  void operator()(const std::string&, std::vector<double>&, const char*, double, double, const char*) {}
  // a text field (fit.road_markings): letters it does not know are rejected
  void operator()(const std::string& n, std::string& v, const char*) {
    const std::string saved = v;
    v = "sxs";
    try {
      validate(*root);
      accepted.push_back(path + n + " = " + v);
    } catch (const std::invalid_argument&) {
    }
    v = saved;
  }
  template <class S>
  void operator()(const std::string& name, S& nested, const char*) {
    const std::string saved = path;
    path += name + ".";
    fields(*this, nested);
    path = saved;
  }
  template <class E>
  void choice(const std::string&, E&, std::initializer_list<std::pair<const char*, E>>, const char*) {}
};

TEST(LaneConfig, ValidateRejectsEveryValueOutsideItsDeclaredRange) {
  LanePipelineConfig c;
  OutOfRangeArchive ar{&c};
  fields(ar, c);
  for (const auto& a : ar.accepted) ADD_FAILURE() << "validate accepted " << a;
}

}  // namespace
}  // namespace auriga::stack
