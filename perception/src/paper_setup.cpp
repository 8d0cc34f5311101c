#include "cmasim/perception/paper_setup.hpp"

#include "cmasim/spec/shape_geometry.hpp"

namespace cmasim::perception::paper {

WorldSpec make_world(const Setup& s) {
  WorldSpec w;
  w.name = "paper_field";
  w.file = "<paper setup>";
  w.duration = 1.0;
  w.arena.size = Vec3(kFieldX, kFieldY, 2.5);
  for (const Eigen::Vector2d& p : s.obstacles_xy) {
    ObstacleSpec o;
    o.shape = ShapeKind::Box;
    o.size = Vec3(s.obstacle_side, s.obstacle_side, s.obstacle_height);
    o.p_WO = Vec3(p.x(), p.y(), 0.5 * s.obstacle_height);
    o.mass = 0.0;
    o.geometry = derive_shape_geometry(o, w.meshes);
    w.obstacles.push_back(o);
  }
  if (s.vehicle) {
    ObstacleSpec v;
    v.shape = ShapeKind::Cylinder;
    v.radius = kVehicleRadius;
    v.height = kVehicleHeight;
    v.p_WO = Vec3(s.vehicle_xy.x(), s.vehicle_xy.y(), 0.5 * kVehicleHeight);
    v.mass = 0.0;
    v.geometry = derive_shape_geometry(v, w.meshes);
    w.obstacles.push_back(v);
  }
  SensorSpec k;
  k.name = "kinect";
  k.position_W = Vec3(0.5 * kFieldX, 0.5 * kFieldY, kCameraHeight);
  k.look_at_W = Vec3(0.5 * kFieldX, 0.5 * kFieldY, 0.0);
  k.noise = s.noise;
  k.shadows = s.shadows;
  k.edge_fattening_px = s.edge_fattening_px;
  k.seed = s.seed;
  k.obstacle_slice = {kObstacleSliceNear, kObstacleSliceFar, true};
  k.vehicle_slice = {kVehicleSliceNear, kVehicleSliceFar, true};
  w.sensors.push_back(k);
  return w;
}

}  // namespace cmasim::perception::paper
