#include "output/trajectory_writer.hpp"

#include <algorithm>
#include <array>

#include "output/fixed_format.hpp"

namespace cmasim {
namespace {

// Column precisions: time to 1 ns, lengths and speeds to 1 um and 1 um/s, quaternions to
// 1e-9, rotor speeds to 0.01 rpm (docs/output.md lists them per column).
constexpr int kTimeDecimals = 9, kLinearDecimals = 6, kQuatDecimals = 9, kRpmDecimals = 2;
// Bytes one number field can take at most, with its comma.
constexpr std::size_t kFieldBytes = 41;

// Writes one CSV row straight into a file's buffer, with a ',' before every field but the first.
// end() finishes the row, and may throw (a full buffer is written out, and the disk may be full):
// so it is a call of its own, never the destructor's work. A destructor that throws terminates
// the process (destructors are noexcept), which is how a full disk once aborted a run.
class RowWriter {
 public:
  RowWriter(OutputFile& f, std::size_t max_bytes)
      : f_(f), begin_(f.reserve(max_bytes)), p_(begin_) {}
  void end() {
    f_.commit_reserved(static_cast<std::size_t>(p_ - begin_));
    f_.end_row();
  }
  RowWriter& num(double v, int decimals) {
    comma();
    p_ = format_fixed(p_, v, decimals);
    return *this;
  }
  RowWriter& vec(const Vec3& v, int decimals) {
    return num(v.x(), decimals).num(v.y(), decimals).num(v.z(), decimals);
  }
  RowWriter& quat(const Quat& q) {
    return num(q.w(), kQuatDecimals)
        .num(q.x(), kQuatDecimals)
        .num(q.y(), kQuatDecimals)
        .num(q.z(), kQuatDecimals);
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

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

TrajectoryWriter::TrajectoryWriter(const WorldSpec& spec, const OutputDir& out,
                                   std::vector<RecordSink*> sinks, bool threaded)
    : spec_(spec), sinks_(std::move(sinks)) {
  for (const VehicleModel& m : spec.models)
    rotor_columns_ = std::max(rotor_columns_, static_cast<int>(m.rotors.size()));
  for (const CommunitySpec& c : spec.communities) community_field_.push_back(csv_field(c.name));
  const std::size_t events = 64 + 4 * (spec.drones.size() + spec.obstacles.size());
  const std::size_t frame_bytes = sizeof(DroneState) * spec.drones.size() +
                                  sizeof(ObstacleState) * spec.obstacles.size() +
                                  sizeof(Event) * events;
  // Without a writer thread one frame is enough: it is written as soon as it is filled.
  frames_.resize(
      threaded ? std::clamp<std::size_t>(kFrameMemory / frame_bytes, kMinFrames, kMaxFrames) : 1);
  wake_batch_ = static_cast<int>(frames_.size()) / 2;
  last_wake_ = std::chrono::steady_clock::now();
  for (Frame& f : frames_) {
    f.drones.resize(spec.drones.size());
    f.obstacles.resize(spec.obstacles.size());
    f.events.reserve(events);
  }

  trajectory_ = std::make_unique<OutputFile>(out, "trajectory.csv", /*hash=*/true);
  obstacles_ = std::make_unique<OutputFile>(out, "obstacles.csv", /*hash=*/true);
  events_ = std::make_unique<OutputFile>(out, "events.csv", /*hash=*/false);
  trajectory_->append(
      "t,drone,community,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx_B,wy_B,wz_B,vsx,vsy,vsz,status");
  for (int r = 0; r < rotor_columns_; ++r) trajectory_->append(",rpm" + std::to_string(r));
  trajectory_->end_row();
  obstacles_->append("t,obstacle,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx_W,wy_W,wz_W");
  obstacles_->end_row();
  events_->append("t,kind,a,b");
  events_->end_row();

  if (threaded) thread_ = std::thread([this] { run(); });
}

TrajectoryWriter::~TrajectoryWriter() {
  finish();
}

void TrajectoryWriter::add_event(double t, const ContactEvent& e) {
  if (failed()) return;
  frames_[current_].events.push_back({t, e});
}

void TrajectoryWriter::add_frame(const SimState& state) {
  if (failed()) return;  // nothing more can be written; the run is being stopped
  Frame& f = frames_[current_];
  f.has_rows = true;
  f.t = state.t;
  // Same sizes every time: element-wise copies, no allocation.
  f.drones = state.drones;
  f.obstacles = state.obstacles;
  if (thread_.joinable()) {
    publish_current();
  } else {
    write_inline();
  }
}

void TrajectoryWriter::write_inline() {
  Frame& f = frames_[current_];
  try {
    write(f);
  } catch (const std::exception& e) {
    error_ = e.what();
    failed_.store(true);
  }
  f.has_rows = false;
  f.events.clear();
}

void TrajectoryWriter::publish_current() {
  std::unique_lock lock(mutex_);
  if (failed()) return;
  ++ready_;
  const int frames = static_cast<int>(frames_.size());
  // Wall time only paces the hand-over; the bytes written do not depend on it.
  const auto now = std::chrono::steady_clock::now();
  if (ready_ >= wake_batch_ || now - last_wake_ >= kMaxWakeInterval) {
    frame_ready_.notify_one();
    last_wake_ = now;
  }
  // The next frame to fill must be free: wait while the writer still holds every other one.
  frame_free_.wait(lock, [&] { return ready_ < frames || failed(); });
  if (failed()) return;
  current_ = (current_ + 1) % frames;
  frames_[current_].has_rows = false;
  frames_[current_].events.clear();
}

void TrajectoryWriter::run() {
  for (;;) {
    int index = 0;
    {
      std::unique_lock lock(mutex_);
      frame_ready_.wait(lock, [this] { return ready_ > 0 || stopping_; });
      if (ready_ == 0) return;  // stopping and drained
      index = next_to_write_;
    }
    try {
      write(frames_[index]);
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      error_ = e.what();
      failed_.store(true);
      frame_free_.notify_all();
      return;
    }
    std::lock_guard lock(mutex_);
    next_to_write_ = (next_to_write_ + 1) % static_cast<int>(frames_.size());
    --ready_;
    frame_free_.notify_one();
  }
}

void TrajectoryWriter::write(const Frame& f) {
  write_rows(f);
  if (sinks_.empty()) return;
  RecordedFrame view;
  view.has_state = f.has_rows;
  view.t = f.t;
  view.drones = f.drones;
  view.obstacles = f.obstacles;
  view.contacts = f.events;
  for (RecordSink* s : sinks_) s->write(view);
}

void TrajectoryWriter::write_rows(const Frame& f) {
  for (const Event& ev : f.events) {
    RowWriter(*events_, 4 * kFieldBytes)
        .num(ev.t, kTimeDecimals)
        .text(to_string(ev.e.kind))
        .integer(ev.e.a)
        .integer(ev.e.b)
        .end();
  }
  if (!f.has_rows) return;
  for (std::size_t i = 0; i < f.drones.size(); ++i) {
    const DroneState& d = f.drones[i];
    const std::string& community = community_field_[spec_.drones[i].community];
    RowWriter row(*trajectory_, (20 + rotor_columns_) * kFieldBytes + community.size());
    row.num(f.t, kTimeDecimals).integer(static_cast<long long>(i)).text(community);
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
    row.end();
  }
  for (std::size_t i = 0; i < f.obstacles.size(); ++i) {
    const ObstacleState& o = f.obstacles[i];
    RowWriter(*obstacles_, 15 * kFieldBytes)
        .num(f.t, kTimeDecimals)
        .integer(static_cast<long long>(i))
        .vec(o.p_WO, kLinearDecimals)
        .vec(o.v_WO_W, kLinearDecimals)
        .quat(o.q_WO)
        .vec(o.w_WO_W, kLinearDecimals)
        .end();
  }
}

std::string TrajectoryWriter::finish(bool keep_partial) {
  if (finished_) return error_;
  finished_ = true;
  if (!thread_.joinable()) {
    // The last (possibly events-only) frame.
    if (!failed() && (!frames_[current_].events.empty() || frames_[current_].has_rows))
      write_inline();
  } else {
    {
      // Hand over the last (possibly events-only) frame and let the writer drain.
      std::lock_guard lock(mutex_);
      if (!frames_[current_].events.empty() || frames_[current_].has_rows) ++ready_;
      stopping_ = true;
      frame_ready_.notify_one();
    }
    thread_.join();
  }
  if (!error_.empty()) return error_;
  const std::array<OutputFile*, 3> files = {trajectory_.get(), obstacles_.get(), events_.get()};
  try {
    for (OutputFile* f : files) f->sync();
    // The sinks complete their files first: if one fails, the CSV files keep their .partial
    // names too, so no file of a failed recording looks complete.
    for (RecordSink* s : sinks_) s->finish();
  } catch (const std::exception& e) {
    error_ = e.what();
    failed_.store(true);
  }
  return keep_partial ? error_ : rename_files();
}

std::string TrajectoryWriter::rename_files() {
  if (!error_.empty()) return error_;
  try {
    for (OutputFile* f : {trajectory_.get(), obstacles_.get(), events_.get()}) f->rename();
  } catch (const std::exception& e) {
    error_ = e.what();
    failed_.store(true);
  }
  return error_;
}

}  // namespace cmasim
