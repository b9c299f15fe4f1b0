// The field-list archives: load with precise errors, save, overrides and the key reference.
#include "auriga/sim/archive.hpp"

#include <gtest/gtest.h>

namespace demo {

enum class Mode { Fast, Careful };

struct Wheel {
  double radius_m = 0.0325;  // m
  int ticks = 20;
};
// before Car, whose defaulted == uses it: declared after it, clang (the sanitizer build of
// scripts/ci-reliability) finds no == for the member and deletes Car's; gcc accepted it
bool operator==(const Wheel& a, const Wheel& b) { return a.radius_m == b.radius_m && a.ticks == b.ticks; }
template <class Ar>
void fields(Ar& ar, Wheel& c) {
  ar("radius_m", c.radius_m, "m", 0.001, 1.0, "wheel radius");
  ar("ticks", c.ticks, "", 1, 10000, "encoder ticks per revolution");
}

struct Car {
  std::string name = "car";
  double mass_kg = 2.0;
  bool enabled = true;
  std::uint64_t seed = 7;
  Mode mode = Mode::Fast;
  std::array<double, 3> color = {0.1, 0.2, 0.3};
  std::vector<double> gains = {1.0, 2.0};
  Wheel wheel;
  std::vector<Wheel> spares;
  bool operator==(const Car&) const = default;
};
template <class Ar>
void fields(Ar& ar, Car& c) {
  ar("name", c.name, "what to call it");
  ar("mass_kg", c.mass_kg, "kg", 0.1, 100.0, "total mass");
  ar("enabled", c.enabled, "", 0, 1, "on or off");
  ar("seed", c.seed, "", 0, 1e18, "random seed");
  ar.choice("mode", c.mode, {{"fast", Mode::Fast}, {"careful", Mode::Careful}}, "how to drive");
  ar("color", c.color, "", 0, 1, "linear RGB");
  ar("gains", c.gains, "", -10, 10, "some gains");
  ar("wheel", c.wheel, "the wheel");
  ar("spares", c.spares, "spare wheels");
}

}  // namespace demo

namespace auriga::sim {
namespace {

demo::Car load(const std::string& text, const OverrideSources* ov = nullptr) {
  demo::Car car;
  YamlReader::read(parse_yaml(text, "car.yaml"), "car.yaml", car, ov);
  return car;
}

std::string error_of(const std::string& text) {
  try {
    load(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(YamlReader, MissingKeysKeepDefaultsAndPresentOnesAreRead) {
  demo::Car car = load("mass_kg: 3.5\nmode: careful\nwheel: {ticks: 40}\nspares: [{radius_m: 0.05}]\n");
  EXPECT_EQ(car.mass_kg, 3.5);
  EXPECT_EQ(car.mode, demo::Mode::Careful);
  EXPECT_EQ(car.wheel.ticks, 40);
  EXPECT_EQ(car.wheel.radius_m, 0.0325);
  ASSERT_EQ(car.spares.size(), 1u);
  EXPECT_EQ(car.spares[0].radius_m, 0.05);
  EXPECT_EQ(car.spares[0].ticks, 20);
}

TEST(YamlReader, UnknownKeyIsAnErrorWithLineColumnAndPath) {
  // line 2, column 3 is where the misspelt key starts (1-based)
  EXPECT_EQ(error_of("wheel:\n  radious_m: 0.1\n").rfind("car.yaml:2:3: wheel.radious_m: unknown key", 0), 0u)
      << error_of("wheel:\n  radious_m: 0.1\n");
}

TEST(YamlReader, WrongTypeAndOutOfRangeNameTheRule) {
  EXPECT_EQ(error_of("mass_kg: heavy\n"), "car.yaml:1:10: mass_kg: expected a number, got \"heavy\"");
  EXPECT_EQ(error_of("mass_kg: 1000\n"), "car.yaml:1:10: mass_kg: expected a number in [0.1, 100.0], got 1000");
  EXPECT_EQ(error_of("wheel: {ticks: 2.5}\n"), "car.yaml:1:16: wheel.ticks: expected an integer, got \"2.5\"");
  EXPECT_EQ(error_of("mode: reckless\n"),
            "car.yaml:1:7: mode: expected one of {fast, careful}, got \"reckless\"");
  EXPECT_EQ(error_of("color: [1, 2]\n"), "car.yaml:1:8: color: expected a list of 3 numbers, got 2");
  EXPECT_EQ(error_of("enabled: maybe\n"), "car.yaml:1:10: enabled: expected true or false, got \"maybe\"");
  EXPECT_EQ(error_of("wheel: 3\n"), "car.yaml:1:8: wheel: expected a map of keys");
  EXPECT_EQ(error_of("spares: [{ticks: 0}]\n"),
            "car.yaml:1:18: spares[0].ticks: expected an integer in [1.0, 10000.0], got 0");
}

TEST(YamlReader, SyntaxErrorHasLineAndColumn) {
  const std::string e = error_of("wheel: {ticks: 3\nmass_kg: 2\n");
  EXPECT_EQ(e.rfind("car.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(YamlReader, DuplicateKeyIsAnErrorNamingBothPositions) {
  EXPECT_EQ(error_of("name: a\nmass_kg: 3\nname: b\n"), "car.yaml:3:1: name: duplicate key (first at car.yaml:1:1)");
  EXPECT_EQ(error_of("wheel:\n  ticks: 3\n  radius_m: 0.03\n  ticks: 4\n"),
            "car.yaml:4:3: wheel.ticks: duplicate key (first at car.yaml:2:3)");
  EXPECT_EQ(error_of("spares:\n  - {ticks: 3}\n  - {ticks: 3, ticks: 5}\n"),
            "car.yaml:3:16: spares[1].ticks: duplicate key (first at car.yaml:3:6)");
  // the same key in different maps, and a map reached twice through an alias, are fine
  EXPECT_EQ(load("wheel: &w {ticks: 3}\nspares: [*w, *w]\n").spares.size(), 2u);
}

TEST(YamlWriter, RoundTripsEveryFieldExactly) {
  demo::Car car;
  car.name = "odd: name";
  car.mass_kg = 0.1 + 0.2;  // not representable shortly: needs all digits
  car.mode = demo::Mode::Careful;
  car.seed = 123456789012345ull;
  car.gains = {1.0 / 3.0, -2.5e-7};
  car.spares = {demo::Wheel{0.04, 12}, demo::Wheel{}};
  const std::string text = YamlWriter::write(car);
  demo::Car back = load(text);
  EXPECT_EQ(back, car) << text;
  EXPECT_EQ(YamlWriter::write(back), text);
}

TEST(Override, SetsNestedKeysAndListElementsAndReportsItsSource) {
  YAML::Node root = parse_yaml("spares: [{ticks: 3}]\n", "car.yaml");
  OverrideSources sources;
  apply_override(root, "wheel.radius_m=0.05", sources);
  apply_override(root, "spares[0].ticks=9", sources);
  apply_override(root, "mode=careful", sources);
  demo::Car car;
  YamlReader::read(root, "car.yaml", car, &sources);
  EXPECT_EQ(car.wheel.radius_m, 0.05);
  EXPECT_EQ(car.spares.at(0).ticks, 9);
  EXPECT_EQ(car.mode, demo::Mode::Careful);

  apply_override(root, "wheel.radius_m=-1", sources);
  try {
    YamlReader::read(root, "car.yaml", car, &sources);
    FAIL() << "expected an error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--set wheel.radius_m=-1: wheel.radius_m: expected a number in [0.001, 1.0], got -1");
  }
  EXPECT_THROW(apply_override(root, "novalue", sources), ScenarioError);
  EXPECT_THROW(apply_override(root, "spares[5].ticks=1", sources), ScenarioError);
}

// a typo in an override's path creates a map the file never had: the error must name the
// --set, not blame the scenario file for a key it does not contain
TEST(Override, MisspeltKeyInTheOverridesPathNamesTheOverrideNotTheFile) {
  YAML::Node root = parse_yaml("mass_kg: 3\nwheel:\n  ticks: 4\n", "car.yaml");
  OverrideSources sources;
  apply_override(root, "wheeel.radius_m=0.05", sources);
  demo::Car car;
  try {
    YamlReader::read(root, "car.yaml", car, &sources);
    FAIL() << "expected an error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--set wheeel.radius_m=0.05: wheeel: unknown key", 0), 0u) << e.what();
  }
  // a typo below a map the file has is the override's too
  root = parse_yaml("mass_kg: 3\nwheel:\n  ticks: 4\n", "car.yaml");
  sources.clear();
  apply_override(root, "wheel.radious_m=0.05", sources);
  try {
    YamlReader::read(root, "car.yaml", car, &sources);
    FAIL() << "expected an error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--set wheel.radious_m=0.05: wheel.radious_m: unknown key", 0), 0u)
        << e.what();
  }
  // the file's own typo keeps its line and column even when an override touches the same map
  root = parse_yaml("wheel:\n  radious_m: 0.1\n", "car.yaml");
  sources.clear();
  apply_override(root, "wheel.ticks=9", sources);
  try {
    YamlReader::read(root, "car.yaml", car, &sources);
    FAIL() << "expected an error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("car.yaml:2:3: wheel.radious_m: unknown key", 0), 0u) << e.what();
  }
}

TEST(DocWriter, ListsEveryKeyWithUnitDefaultAndRange) {
  const auto rows = DocWriter::collect(demo::Car{});
  std::vector<std::string> paths;
  for (const auto& r : rows) paths.push_back(r.path);
  EXPECT_EQ(paths, (std::vector<std::string>{"name", "mass_kg", "enabled", "seed", "mode", "color", "gains",
                                             "wheel", "wheel.radius_m", "wheel.ticks", "spares",
                                             "spares[].radius_m", "spares[].ticks"}));
  EXPECT_EQ(rows[1].unit, "kg");
  EXPECT_EQ(rows[1].default_value, "2.0");
  EXPECT_EQ(rows[1].range, "[0.1, 100.0]");
  EXPECT_EQ(rows[4].type, "one of {fast, careful}");
  EXPECT_NE(doc_table_markdown(rows).find("| `wheel.radius_m` | number | m | `0.0325` |"), std::string::npos);
}

}  // namespace
}  // namespace auriga::sim
