#pragma once
// The paper's Fig. 11, its practical validation, in simulation: the same instances as
// `cmasim verify` (the 240 x 180 cm field, 1-4 squares of 25 cm^2, 5 placements x 3 trials),
// but CMA plans on what an overhead Kinect V1 at 2.10 m sees. Vehicle and obstacles are both
// found by slicing (Algorithm 8): obstacles are 16 cm boxes (tops at 1.94 m), the vehicle a
// 10 cm cylinder of radius 2.5 cm (top at 2.00 m). The vehicle moves kinematically along its
// setpoints (p += v dt); it is perceived at each frame and dead-reckoned on its commanded
// velocity between frames. Obstacles reach CMA as cylinders of radius sqrt(A / pi) + margin.
//
// The reference is the ground-truth run of `cmasim verify` (`cma`, true boxes, true position).
// Path lengths are measured on the vehicle's true positions, plus the last leg to the goal, as
// there. A contact is a true position inside an obstacle grown by the clearance (2.5 cm).
#include <vector>

#include "cmasim/planner/verify/protocol.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::perception {

struct Figure11Options {
  planner::verify::ProtocolOptions protocol;  // the verify protocol (cm, field frame F)
  SensorNoise noise = SensorNoise::Realistic;
  bool shadows = true;
  double sensor_rate = 10.0;  // the paper's Kinect ran at 10 fps [Hz]
  double margin_cm = 1.0;     // added to sqrt(A / pi) [cm of the field]
  std::uint64_t sensor_seed = 1;
  int max_instances = -1;  // run only the first N instances (tests); -1: all
};

struct Figure11Run {
  int obstacles = 0, placement = 0, trial = 0;
  bool truth_reached = false, perceived_reached = false;
  double truth_length = 0.0, perceived_length = 0.0;  // [cm]
  int truth_contacts = 0, perceived_contacts = 0;     // ticks in contact
  double deviation = 0.0;             // (perceived - truth) / truth [%], when both reached
  double goal_error_cm = 0.0;         // true distance to the goal when it believed it arrived
  double max_vehicle_error_cm = 0.0;  // worst perceived - true vehicle position, at frames
};

std::vector<Figure11Run> figure11(const Figure11Options& options);

}  // namespace cmasim::perception
