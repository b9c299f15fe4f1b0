// Fuzz target: the sweep file loader (plan expansion included). Bad input must be a
// ScenarioError; every planned run must have a unique id and its overrides.
#include <set>

#include "auriga/sim/archive.hpp"
#include "auriga/sim/sweep.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auriga::sim::SweepPlan plan;
  try {
    plan = auriga::sim::load_sweep_text(text, "/nonexistent/fuzz_sweep.yaml");
  } catch (const auriga::sim::ScenarioError&) {
    return 0;
  }
  std::set<std::string> ids;
  for (const auto& r : plan.runs) {
    if (!ids.insert(r.id).second) auriga::fuzz::invariant_failed("two runs share the id " + r.id);
    if (r.values.size() != plan.config.vary.size()) auriga::fuzz::invariant_failed("a run without a value per key");
  }
  return 0;
}
