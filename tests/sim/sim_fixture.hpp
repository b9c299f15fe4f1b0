// One fixture for closed-loop tests, read like a script:
//   SimFixture f(R"(track: {preset: oval})"); f.run_for(5.0); EXPECT_LT(f.metrics().rms_lateral_m, 0.02);
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "auriga/sim/runner.hpp"
#include "auriga/sim/scenario.hpp"

namespace auriga::sim::test {

class SimFixture {
 public:
  explicit SimFixture(const std::string& yaml, const std::vector<std::string>& overrides = {})
      : scenario_(load_scenario_text(yaml, "<test scenario>", overrides)),
        runner_(std::make_unique<Runner>(scenario_)) {}

  void run_for(double seconds) { runner_->run_for(seconds); }
  Metrics metrics() const { return runner_->metrics(); }
  Runner& runner() { return *runner_; }
  const Scenario& scenario() const { return scenario_; }
  const std::vector<TickRecord>& records() const { return runner_->records(); }
  const TickRecord& last() const { return runner_->records().back(); }

 private:
  Scenario scenario_;
  std::unique_ptr<Runner> runner_;
};

}  // namespace auriga::sim::test
