#include <algorithm>
#include <cmath>

#include "cmasim/spec/world_spec.hpp"

namespace cmasim {

double VehicleModel::bounding_radius() const {
  switch (collision) {
    case CollisionKind::Sphere:
      return collision_radius;
    case CollisionKind::Cylinder:
      // sqrt, not hypot: IEEE-exact everywhere, so spawn and placement checks are too.
      return std::sqrt(collision_radius * collision_radius +
                       0.25 * collision_height * collision_height);
    case CollisionKind::Box:
      return 0.5 * collision_size.norm();
  }
  return collision_radius;
}

double VehicleModel::hover_rpm(double g) const {
  if (rotors.empty() || kf <= 0.0 || g <= 0.0) return 0.0;
  return std::sqrt(mass * g / (static_cast<double>(rotors.size()) * kf));
}

}  // namespace cmasim
