#include "commands.hpp"

namespace auriga::app {

void register_track(CLI::App& /*app*/) {}

}  // namespace auriga::app
