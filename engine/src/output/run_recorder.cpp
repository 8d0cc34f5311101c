#include "output/run_recorder.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>

namespace cmasim {
namespace {

// Appends a number in shortest round-trip form (bit-exact when read back).
void put(OutputFile& f, double v) {
  char* p = f.reserve(32);
  const auto r = std::to_chars(p, p + 32, v);
  f.commit_reserved(static_cast<std::size_t>(r.ptr - p));
}
void put(OutputFile& f, long long v) {
  char* p = f.reserve(24);
  const auto r = std::to_chars(p, p + 24, v);
  f.commit_reserved(static_cast<std::size_t>(r.ptr - p));
}
void sep(OutputFile& f) { f.append(","); }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// Minimum where NaN means "no sample yet" and non-finite samples are ignored.
double min_or_none(double current, double sample) {
  if (!std::isfinite(sample)) return current;
  return std::isnan(current) ? sample : std::min(current, sample);
}

}  // namespace

// Metrics look for neighbours within this range [m]; farther ones are reported as "none".
constexpr double kProximityRange = 5.0;

RunRecorder::RunRecorder(const WorldSpec& spec, const std::string& out_dir)
    : spec_(spec), proximity_(spec, kProximityRange) {
  const std::size_t n = spec.drones.size();
  for (const VehicleModel& m : spec.models)
    rotor_columns_ = std::max(rotor_columns_, static_cast<int>(m.rotors.size()));
  last_p_W_.resize(n);
  drones_.resize(n);
  separation_.resize(n);
  clearance_.resize(n);
  last_status_.assign(n, planner::PlanStatus::Moving);
  stall_events_.assign(n, 0);
  drone_obstacle_.assign(n, 0);
  community_drone_drone_.assign(spec.communities.size(), 0);
  order_sum_.assign(spec.communities.size(), 0.0);
  order_samples_.assign(spec.communities.size(), 0);
  for (const CommunitySpec& c : spec.communities) community_field_.push_back(csv_field(c.name));
  for (std::size_t i = 0; i < n; ++i) {
    drones_[i].id = static_cast<int>(i);
    drones_[i].community = spec.drones[i].community;
  }
  if (out_dir.empty()) return;

  std::filesystem::create_directories(out_dir);
  trajectory_ = std::make_unique<OutputFile>(out_dir + "/trajectory.csv", /*hash=*/true);
  obstacles_ = std::make_unique<OutputFile>(out_dir + "/obstacles.csv", false);
  events_ = std::make_unique<OutputFile>(out_dir + "/events.csv", false);
  trajectory_->append("t,drone,community,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,vsx,vsy,vsz,status");
  for (int r = 0; r < rotor_columns_; ++r) trajectory_->append(",rpm" + std::to_string(r));
  trajectory_->end_row();
  obstacles_->append("t,obstacle,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz");
  obstacles_->end_row();
  events_->append("t,kind,a,b");
  events_->end_row();
}

void RunRecorder::on_start(const WorldSpec& /*spec*/, const SimState& state) {
  for (std::size_t i = 0; i < state.drones.size(); ++i) last_p_W_[i] = state.drones[i].p_WB;
  record_rows(state);
}

void RunRecorder::on_step(const WorldSpec& /*spec*/, const SimState& state) {
  // Path length, every step.
  for (std::size_t i = 0; i < state.drones.size(); ++i) {
    drones_[i].path_length += (state.drones[i].p_WB - last_p_W_[i]).norm();
    last_p_W_[i] = state.drones[i].p_WB;
    const planner::PlanStatus s = state.drones[i].status;
    if (s == planner::PlanStatus::Stalled && last_status_[i] != s) ++stall_events_[i];
    last_status_[i] = s;
  }
  // Contacts that started, every step.
  for (const ContactEvent& e : state.new_contacts) {
    ++collisions_[static_cast<int>(e.kind)];
    switch (e.kind) {
      case ContactKind::DroneObstacle:
        ++drone_obstacle_[e.a];
        ++drones_[e.a].collisions;
        break;
      case ContactKind::DroneDrone: {
        // Counted once per community involved.
        const int ca = spec_.drones[e.a].community, cb = spec_.drones[e.b].community;
        ++community_drone_drone_[ca];
        if (cb != ca) ++community_drone_drone_[cb];
        ++drones_[e.a].collisions;
        ++drones_[e.b].collisions;
        break;
      }
      case ContactKind::DroneArena: ++drones_[e.a].collisions; break;
      default: break;
    }
    if (events_) {
      put(*events_, state.t);
      events_->append(",");
      events_->append(to_string(e.kind));
      sep(*events_);
      put(*events_, static_cast<long long>(e.a));
      sep(*events_);
      put(*events_, static_cast<long long>(e.b));
      events_->end_row();
    }
  }
  if (state.tick >= next_record_tick_) record_rows(state);
}

void RunRecorder::record_rows(const SimState& state) {
  ++records_done_;
  next_record_tick_ = static_cast<std::int64_t>(std::ceil(
      static_cast<double>(records_done_) * spec_.physics.rate_hz / spec_.record.rate_hz - 1e-9));
  sample_metrics(state);
  if (!trajectory_) return;

  for (std::size_t i = 0; i < state.drones.size(); ++i) {
    const DroneState& d = state.drones[i];
    OutputFile& f = *trajectory_;
    put(f, state.t);
    sep(f);
    put(f, static_cast<long long>(i));
    sep(f);
    f.append(community_field_[spec_.drones[i].community]);
    for (double v : {d.p_WB.x(), d.p_WB.y(), d.p_WB.z(), d.q_WB.w(), d.q_WB.x(), d.q_WB.y(),
                     d.q_WB.z(), d.v_WB_W.x(), d.v_WB_W.y(), d.v_WB_W.z(), d.w_WB_B.x(),
                     d.w_WB_B.y(), d.w_WB_B.z(), d.v_setpoint_W.x(), d.v_setpoint_W.y(),
                     d.v_setpoint_W.z()}) {
      sep(f);
      put(f, v);
    }
    sep(f);
    put(f, static_cast<long long>(d.status));
    const int n_rotors = static_cast<int>(spec_.models[spec_.drones[i].model].rotors.size());
    for (int r = 0; r < rotor_columns_; ++r) {
      sep(f);
      if (r < n_rotors) put(f, d.rotor_rpm[r]);
    }
    f.end_row();
  }
  for (std::size_t i = 0; i < state.obstacles.size(); ++i) {
    const ObstacleState& o = state.obstacles[i];
    OutputFile& f = *obstacles_;
    put(f, state.t);
    sep(f);
    put(f, static_cast<long long>(i));
    for (double v : {o.p_WO.x(), o.p_WO.y(), o.p_WO.z(), o.v_WO_W.x(), o.v_WO_W.y(), o.v_WO_W.z(),
                     o.q_WO.w(), o.q_WO.x(), o.q_WO.y(), o.q_WO.z(), o.w_WO_W.x(), o.w_WO_W.y(),
                     o.w_WO_W.z()}) {
      sep(f);
      put(f, v);
    }
    f.end_row();
  }
}

void RunRecorder::sample_metrics(const SimState& state) {
  if (state.drones.empty()) return;
  proximity_.compute(state, separation_, clearance_);
  for (std::size_t i = 0; i < state.drones.size(); ++i) {
    drones_[i].min_separation = min_or_none(drones_[i].min_separation, separation_[i]);
    drones_[i].min_clearance = min_or_none(drones_[i].min_clearance, clearance_[i]);
  }
  // Order parameter per community: mean pairwise cosine of velocities,
  // (|sum u|^2 - n) / (n (n - 1)) for unit velocities u, over members that move.
  for (std::size_t c = 0; c < spec_.communities.size(); ++c) {
    Vec3 sum = Vec3::Zero();
    int n = 0;
    for (std::size_t i = 0; i < state.drones.size(); ++i) {
      if (spec_.drones[i].community != static_cast<int>(c)) continue;
      const double speed = state.drones[i].v_WB_W.norm();
      if (speed < 0.05) continue;
      sum += state.drones[i].v_WB_W / speed;
      ++n;
    }
    if (n < 2) continue;
    order_sum_[c] += (sum.squaredNorm() - n) / (static_cast<double>(n) * (n - 1));
    ++order_samples_[c];
  }
}

void RunRecorder::finish() {
  for (auto* f : {trajectory_.get(), obstacles_.get(), events_.get()})
    if (f) f->commit();
}

void RunRecorder::fill(RunResult& result, const SimState& state) {
  for (int k = 0; k < kContactKinds; ++k) result.collisions[k] = collisions_[k];
  if (trajectory_) result.trajectory_sha256 = trajectory_->sha256_hex();
  result.drones = drones_;
  for (std::size_t i = 0; i < state.drones.size(); ++i) {
    result.drones[i].reached = state.drones[i].reached;
    result.drones[i].time_to_goal = state.drones[i].time_to_goal;
  }
  result.communities.clear();
  for (std::size_t c = 0; c < spec_.communities.size(); ++c) {
    CommunityResult cr;
    cr.name = spec_.communities[c].name;
    int members = 0;
    bool all = true;
    double last = 0.0, ratio_sum = 0.0;
    for (std::size_t i = 0; i < result.drones.size(); ++i) {
      const DroneResult& d = result.drones[i];
      if (d.community != static_cast<int>(c)) continue;
      ++members;
      all = all && d.reached;
      last = std::max(last, d.time_to_goal);
      cr.mean_path_length += d.path_length;
      const double straight = (spec_.drones[i].goal_W - spec_.drones[i].start_W).norm();
      ratio_sum += straight > 0.0 ? d.path_length / straight : 1.0;
      cr.drone_obstacle_contacts += drone_obstacle_[i];
      cr.min_separation = min_or_none(cr.min_separation, d.min_separation);
      cr.min_clearance = min_or_none(cr.min_clearance, d.min_clearance);
      cr.stall_events += stall_events_[i];
    }
    cr.drone_drone_contacts = community_drone_drone_[c];
    if (members > 0) {
      cr.mean_path_length /= members;
      cr.path_ratio = ratio_sum / members;
    }
    cr.success = members > 0 && all;
    cr.time_to_goal = cr.success ? last : -1.0;
    cr.order_parameter = order_samples_[c] > 0 ? order_sum_[c] / order_samples_[c] : 0.0;
    result.communities.push_back(cr);
  }
}

}  // namespace cmasim
