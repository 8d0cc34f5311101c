#include "cmasim/perception/figure11.hpp"

#include <algorithm>
#include <cmath>

#include "cmasim/perception/blob_detector.hpp"
#include "cmasim/perception/depth_sensor.hpp"
#include "cmasim/perception/paper_setup.hpp"
#include "cmasim/perception/perceived_obstacles.hpp"
#include "cmasim/perception/tracker.hpp"
#include "cmasim/planner/planner.hpp"
#include "cmasim/planner/verify/methods.hpp"

namespace cmasim::perception {
namespace {

namespace v = planner::verify;
constexpr double kCmToM = 0.01;      // the field in metres, as the sensor sees it
constexpr double kPlanScale = 10.0;  // CMA flies the field at 1 cm = 0.1 m (verify/methods.cpp)

Figure11Run run_one(const v::Instance& inst, const Figure11Options& o) {
  Figure11Run run;
  run.obstacles = inst.obstacles;
  run.placement = inst.placement;
  run.trial = inst.trial;
  const v::ProtocolOptions& po = o.protocol;
  const v::MethodResult truth = v::run_method(v::Method::Cma, inst, po, false);
  run.truth_reached = truth.reached;
  run.truth_length = truth.length;
  run.truth_contacts = truth.contact_ticks;

  paper::Setup setup;
  for (const v::Square& s : inst.squares) setup.obstacles_xy.emplace_back(s.center_F * kCmToM);
  setup.obstacle_side = 2.0 * inst.squares.front().half * kCmToM;
  setup.vehicle = true;
  setup.vehicle_xy = inst.start_F * kCmToM;
  setup.noise = o.noise;
  setup.shadows = o.shadows;
  setup.seed = o.sensor_seed;
  const WorldSpec world = paper::make_world(setup);
  DepthSensor sensor(world, 0);
  BlobDetector detector(sensor.spec(), sensor.intrinsics(), sensor.pose_WC(), sensor.background());
  Tracker tracker;
  const std::size_t vi = inst.squares.size();  // the vehicle's obstacle index
  SimState st;
  for (const ObstacleSpec& ob : world.obstacles)
    st.obstacles.push_back({ob.p_WO, ob.q_WO, Vec3::Zero(), Vec3::Zero()});

  const planner::PlannerConfig cfg = v::cma_config(v::Method::Cma, po);
  std::unique_ptr<planner::Planner> plan = planner::make_planner(cfg, 1);
  const double dt = 1.0 / cfg.rate;
  const double vmax_field = cfg.vmax / kPlanScale;  // [m/s] on the field
  const Vec3 goal_m(inst.goal_F.x() * kCmToM, inst.goal_F.y() * kCmToM, 0.0);
  const double tol_m = std::max(po.tolerance * kCmToM, vmax_field * dt);
  const double duration =
      po.time_factor * (inst.goal_F - inst.start_F).norm() * kCmToM / vmax_field + 1.0;
  const planner::ArenaBounds arena{
      Vec3::Zero(), Vec3(paper::kFieldX * kPlanScale, paper::kFieldY * kPlanScale, 1.0)};
  plan->prepare(arena, 1, 256);

  Vec3 p_true(inst.start_F.x() * kCmToM, inst.start_F.y() * kCmToM, 0.0);  // field [m]
  Vec3 p_est = p_true, v_cmd = Vec3::Zero();
  std::vector<planner::ObstacleState> obstacles;
  std::vector<Detection> dets;
  std::vector<planner::PlanOutput> out(1);
  const int member = 0;
  const Vec3 goal_plan = goal_m * kPlanScale + Vec3(0, 0, 0.5);
  std::int64_t frame = 0;
  DepthFrame f;
  double length_m = 0.0;
  const double clearance_m = po.clearance * kCmToM;
  bool arrived = false;
  for (double t = 0.0; t <= duration; t += dt) {
    if (t >= frame / o.sensor_rate - 1e-9) {
      st.t = t;
      st.obstacles[vi].p_WO = Vec3(p_true.x(), p_true.y(), 0.5 * paper::kVehicleHeight);
      sensor.capture(st, frame, f);
      ++frame;
      const auto blobs = detector.detect(f.z_m, {});
      dets.clear();
      const Blob* vehicle = nullptr;
      double best = 1e300;
      for (const Blob& b : blobs) {
        if (b.cls == BlobClass::Obstacle) {
          dets.push_back(to_detection(b, sensor.pose_WC().translation(), PerceivedShape::Cylinder));
          continue;
        }
        const double d = std::hypot(b.p_W.x() - p_est.x(), b.p_W.y() - p_est.y());
        if (d < best) {
          best = d;
          vehicle = &b;
        }
      }
      tracker.update(dets, t);
      if (vehicle != nullptr && best < 0.15) {
        p_est = Vec3(vehicle->p_W.x(), vehicle->p_W.y(), 0.0);
        run.max_vehicle_error_cm =
            std::max(run.max_vehicle_error_cm, (p_est - p_true).norm() / kCmToM);
      }
      obstacles.clear();
      for (const Track& tr : tracker.tracks()) {
        if (!tr.confirmed) continue;
        planner::ObstacleState ob =
            to_planner_obstacle(tr, t, PerceivedShape::Cylinder, o.margin_cm * kCmToM);
        // To the planner's scale.
        ob.p_W = Vec3(ob.p_W.x() * kPlanScale, ob.p_W.y() * kPlanScale, 0.5);
        ob.v_W *= kPlanScale;
        ob.half_extents_O =
            Vec3(ob.half_extents_O.x() * kPlanScale, ob.half_extents_O.y() * kPlanScale, 0.5);
        ob.bounding_radius = ob.half_extents_O.norm();
        obstacles.push_back(ob);
      }
    }
    // The vehicle believes it arrived when its estimate is inside the tolerance.
    if ((p_est - goal_m).norm() <= tol_m) {
      arrived = true;
      break;
    }
    planner::AgentState agent;
    agent.p_W = p_est * kPlanScale + Vec3(0, 0, 0.5);
    agent.v_W = v_cmd * kPlanScale;
    agent.radius = clearance_m * kPlanScale;
    const planner::Snapshot snap{t, std::span(&agent, 1), obstacles, arena};
    const planner::CommunityTask task{std::span(&member, 1), std::span(&goal_plan, 1),
                                      tol_m * kPlanScale};
    plan->plan(snap, task, dt, out);
    v_cmd = out[0].v_setpoint_W / kPlanScale;
    v_cmd.z() = 0.0;
    const Vec3 step = v_cmd * dt;
    p_true += step;
    p_est += step;  // dead reckoning on the command until the next frame
    length_m += step.norm();
    for (const v::Square& s : inst.squares) {
      const Eigen::Vector2d d =
          (p_true.head<2>() / kCmToM - s.center_F).cwiseAbs() - Eigen::Vector2d::Constant(s.half);
      if ((d.x() < 0 && d.y() < 0) || d.cwiseMax(0.0).norm() * kCmToM < clearance_m) {
        ++run.perceived_contacts;
        break;
      }
    }
  }
  run.perceived_reached = arrived;
  run.goal_error_cm = (p_true - goal_m).norm() / kCmToM;
  run.perceived_length = length_m / kCmToM + (arrived ? run.goal_error_cm : 0.0);
  if (run.truth_reached && run.perceived_reached)
    run.deviation = 100.0 * (run.perceived_length - run.truth_length) / run.truth_length;
  return run;
}

}  // namespace

std::vector<Figure11Run> figure11(const Figure11Options& o) {
  const planner::PlannerConfig cma = v::cma_config(v::Method::Cma, o.protocol);
  const std::vector<v::Instance> instances = v::generate_instances(o.protocol, cma);
  std::vector<Figure11Run> runs;
  for (const v::Instance& inst : instances) {
    if (o.max_instances >= 0 && static_cast<int>(runs.size()) >= o.max_instances) break;
    runs.push_back(run_one(inst, o));
  }
  return runs;
}

}  // namespace cmasim::perception
