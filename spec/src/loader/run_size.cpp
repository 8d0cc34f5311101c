#include "loader/run_size.hpp"

#include <algorithm>
#include <cmath>

namespace cmasim::loader {
namespace {

// Widths of the row's fields at their fixed decimals with a single integer digit: time to 1e-9
// ("0.000000000"), lengths and speeds to 1e-6 ("0.000000"), quaternions to 1e-9, rpm to 1e-2.
constexpr std::size_t kTime = 11, kLinear = 8, kQuat = 11, kRpm = 4;

std::size_t csv_field_bytes(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s.size();
  return s.size() + 2 + static_cast<std::size_t>(std::count(s.begin(), s.end(), '"'));
}

}  // namespace

std::size_t min_trajectory_row_bytes(std::size_t community_field, int rotor_columns,
                                     int model_rotors) {
  // t, drone, community, x y z, qw qx qy qz, vx vy vz, wx wy wz, vsx vsy vsz, status, rpm...
  const std::size_t fields = 20 + static_cast<std::size_t>(rotor_columns);
  return kTime + 1 + community_field + 3 * kLinear + 4 * kQuat + 9 * kLinear + 1 +
         kRpm * static_cast<std::size_t>(model_rotors) + (fields - 1) + 1;
}

std::size_t min_obstacle_row_bytes() {
  // t, obstacle, x y z, vx vy vz, qw qx qy qz, wx wy wz
  return kTime + 1 + 9 * kLinear + 4 * kQuat + 14 + 1;
}

RunSize estimate_run_size(const WorldSpec& w, long long obstacle_count) {
  RunSize s;
  if (!(w.duration > 0.0) || !(w.physics.rate_hz > 0.0) || !(w.record.rate_hz > 0.0)) return s;
  s.steps = std::ceil(w.duration * w.physics.rate_hz);
  s.frames = std::floor(w.duration * w.record.rate_hz) + 1.0;
  int rotor_columns = 0;
  for (const VehicleModel& m : w.models)
    rotor_columns = std::max(rotor_columns, static_cast<int>(m.rotors.size()));
  double row_bytes = 0.0;  // one row per drone of a frame
  for (const CommunitySpec& c : w.communities) {
    if (c.count <= 0) continue;
    const int rotors = c.model >= 0 && c.model < static_cast<int>(w.models.size())
                           ? static_cast<int>(w.models[c.model].rotors.size())
                           : 0;
    s.drones += c.count;
    row_bytes +=
        static_cast<double>(c.count) * static_cast<double>(min_trajectory_row_bytes(
                                           csv_field_bytes(c.name), rotor_columns, rotors));
  }
  s.obstacles = static_cast<double>(obstacle_count);
  s.trajectory_bytes = s.frames * row_bytes;
  s.obstacle_bytes = s.frames * s.obstacles * static_cast<double>(min_obstacle_row_bytes());
  return s;
}

}  // namespace cmasim::loader
