// The renderer's sign and traffic-light truth in the stack's class ids (stack/signs.hpp): a sign
// is its tracks::SignType value, a light 9 + its tracks::LightState (red, yellow, green).
#pragma once

#include "auriga/render/renderer.hpp"
#include "auriga/stack/signs.hpp"

namespace auriga::sim {

/// The stack class id (stack::SignClass value) of a truth box.
inline int sign_class_id(const render::SignBox& b) {
  if (b.kind == render::SignBox::Kind::Light)
    return static_cast<int>(stack::SignClass::TrafficLightRed) + static_cast<int>(b.light);
  return static_cast<int>(b.type);
}

}  // namespace auriga::sim
