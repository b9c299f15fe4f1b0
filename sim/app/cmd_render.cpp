#include "commands.hpp"

namespace auriga::app {

void register_render(CLI::App& /*app*/) {}

}  // namespace auriga::app
