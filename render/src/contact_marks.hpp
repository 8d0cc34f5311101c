#pragma once
// How flight.png and paths.png mark a drone's contacts: one colour and one label per kind, the
// same in both pictures. Not the communities' palette (renderer.cpp), so that a mark never reads
// as a drone's line.
#include <string>

#include "cmasim/render/canvas.hpp"
#include "cmasim/spec/sim_state.hpp"

namespace cmasim::render {

// The kinds a drone takes part in, in the order the legends list them.
inline constexpr ContactKind kDroneContactKinds[] = {
    ContactKind::DroneObstacle, ContactKind::DroneDrone, ContactKind::DroneArena};

inline Rgba contact_color(ContactKind k) {
  switch (k) {
    case ContactKind::DroneObstacle:
      return {230, 0, 0, 255};  // red
    case ContactKind::DroneDrone:
      return {150, 0, 190, 255};  // violet
    default:
      return {20, 20, 20, 255};  // drone-arena: black, like the arena's outline
  }
}

// "drone–obstacle", "drone–drone", "drone–arena".
inline const char* contact_kind_name(ContactKind k) {
  return k == ContactKind::DroneObstacle ? "drone\u2013obstacle"
         : k == ContactKind::DroneDrone  ? "drone\u2013drone"
                                         : "drone\u2013arena";
}

// "drone–obstacle contacts (3)"; "contact (1)" in the singular.
inline std::string contact_label(ContactKind k, long long n) {
  return std::string(contact_kind_name(k)) + (n == 1 ? " contact" : " contacts") + " (" +
         std::to_string(n) + ")";
}

}  // namespace cmasim::render
