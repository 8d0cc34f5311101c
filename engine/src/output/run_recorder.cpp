#include "output/run_recorder.hpp"

#include "output/fixed_format.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace cmasim {
namespace {

// Column precisions: time to 1 ns, lengths and speeds to 1 um and 1 um/s, quaternions to
// 1e-9, rotor speeds to 0.01 rpm (docs/output.md lists them per column).
constexpr int kTimeDecimals = 9, kLinearDecimals = 6, kQuatDecimals = 9, kRpmDecimals = 2;

// Writes one CSV row straight into the file's buffer: fields are appended with a ',' before
// each but the first.
class RowWriter {
 public:
  RowWriter(OutputFile& f, std::size_t max_bytes) : f_(f), begin_(f.reserve(max_bytes)), p_(begin_) {}
  ~RowWriter() {
    f_.commit_reserved(static_cast<std::size_t>(p_ - begin_));
    f_.end_row();
  }
  RowWriter& num(double v, int decimals) {
    comma();
    p_ = format_fixed(p_, v, decimals);
    return *this;
  }
  RowWriter& vec(const Vec3& v, int decimals) { return num(v.x(), decimals).num(v.y(), decimals).num(v.z(), decimals); }
  RowWriter& quat(const Quat& q) {
    return num(q.w(), kQuatDecimals).num(q.x(), kQuatDecimals).num(q.y(), kQuatDecimals).num(q.z(), kQuatDecimals);
  }
  RowWriter& integer(long long v) {
    comma();
    p_ = format_int(p_, v);
    return *this;
  }
  RowWriter& text(std::string_view s) {
    comma();
    std::memcpy(p_, s.data(), s.size());
    p_ += s.size();
    return *this;
  }
  RowWriter& empty() {
    comma();
    return *this;
  }

 private:
  void comma() {
    if (p_ != begin_) *p_++ = ',';
  }
  OutputFile& f_;
  char* begin_;
  char* p_;
};

// Bytes a row can take at most: 40 per number field, plus the text fields.
constexpr std::size_t kFieldBytes = 41;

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
// Small ranges keep the grid query cheap; near misses are what the metrics are for.
constexpr double kProximityRange = 1.0;
// Proximity metrics are sampled at most this often (contacts themselves are exact, per step).
constexpr double kMaxMetricsRateHz = 30.0;

RunRecorder::RunRecorder(const WorldSpec& spec, const std::string& out_dir)
    : spec_(spec),
      proximity_(spec, kProximityRange),
      metrics_rate_hz_(std::min(kMaxMetricsRateHz, spec.record.rate_hz)) {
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
      RowWriter(*events_, 4 * kFieldBytes)
          .num(state.t, kTimeDecimals)
          .text(to_string(e.kind))
          .integer(e.a)
          .integer(e.b);
    }
  }
  if (state.tick >= next_record_tick_) record_rows(state);
}

void RunRecorder::record_rows(const SimState& state) {
  ++records_done_;
  next_record_tick_ = static_cast<std::int64_t>(std::ceil(
      static_cast<double>(records_done_) * spec_.physics.rate_hz / spec_.record.rate_hz - 1e-9));
  if (state.tick >= next_metrics_tick_) {
    ++metrics_done_;
    next_metrics_tick_ = static_cast<std::int64_t>(std::ceil(
        static_cast<double>(metrics_done_) * spec_.physics.rate_hz / metrics_rate_hz_ - 1e-9));
    sample_metrics(state);
  }
  if (!trajectory_) return;

  for (std::size_t i = 0; i < state.drones.size(); ++i) {
    const DroneState& d = state.drones[i];
    const std::string& community = community_field_[spec_.drones[i].community];
    RowWriter row(*trajectory_, (20 + rotor_columns_) * kFieldBytes + community.size());
    row.num(state.t, kTimeDecimals).integer(static_cast<long long>(i)).text(community);
    row.vec(d.p_WB, kLinearDecimals).quat(d.q_WB);
    row.vec(d.v_WB_W, kLinearDecimals).vec(d.w_WB_B, kLinearDecimals);
    row.vec(d.v_setpoint_W, kLinearDecimals).integer(static_cast<long long>(d.status));
    const int n_rotors = static_cast<int>(spec_.models[spec_.drones[i].model].rotors.size());
    for (int r = 0; r < rotor_columns_; ++r) {
      if (r < n_rotors) {
        row.num(d.rotor_rpm[r], kRpmDecimals);
      } else {
        row.empty();
      }
    }
  }
  for (std::size_t i = 0; i < state.obstacles.size(); ++i) {
    const ObstacleState& o = state.obstacles[i];
    RowWriter(*obstacles_, 15 * kFieldBytes)
        .num(state.t, kTimeDecimals)
        .integer(static_cast<long long>(i))
        .vec(o.p_WO, kLinearDecimals)
        .vec(o.v_WO_W, kLinearDecimals)
        .quat(o.q_WO)
        .vec(o.w_WO_W, kLinearDecimals);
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
