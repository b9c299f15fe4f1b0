// The classic backend (being written).
#include <stdexcept>

#include "signs_internal.hpp"

namespace auriga::stack::detail {

std::unique_ptr<SignDetector> make_classic_detector(const SignsConfig& c) {
  throw std::invalid_argument(c.model + ": signs.backend classic is not available in this build yet");
}

}  // namespace auriga::stack::detail
