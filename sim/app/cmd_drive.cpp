#include "commands.hpp"

namespace auriga::app {

void register_drive(CLI::App& /*app*/) {}

}  // namespace auriga::app
