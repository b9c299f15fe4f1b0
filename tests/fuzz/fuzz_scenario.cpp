// Fuzz target: the scenario loader with --set overrides. The input is a scenario file; its
// "#set key=value" lines (YAML comments) are also passed as --set overrides. Bad input must
// be a ScenarioError; a scenario that loads must save and load back to the same text.
#include "auriga/sim/scenario.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::vector<std::string> overrides = auriga::fuzz::set_lines(text);
  auriga::sim::Scenario s;
  try {
    s = auriga::sim::load_scenario_text(text, "fuzz.yaml", overrides, "/nonexistent");
  } catch (const auriga::sim::ScenarioError&) {
    return 0;
  }
  const std::string saved = auriga::sim::save_scenario(s);
  try {
    const auriga::sim::Scenario again = auriga::sim::load_scenario_text(saved, "resolved.yaml", {}, "/nonexistent");
    if (auriga::sim::save_scenario(again) != saved) auriga::fuzz::invariant_failed("the resolved scenario does not load back the same");
  } catch (const auriga::sim::ScenarioError& e) {
    auriga::fuzz::invariant_failed(std::string("the resolved scenario does not load: ") + e.what());
  }
  return 0;
}
