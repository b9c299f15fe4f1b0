#include "commands.hpp"

namespace auriga::app {

void register_lanes(CLI::App& /*app*/) {}

}  // namespace auriga::app
