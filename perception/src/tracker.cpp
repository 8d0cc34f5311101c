#include "cmasim/perception/tracker.hpp"

#include <algorithm>
#include <cmath>

namespace cmasim::perception {
namespace {

double horizontal_d2(const Vec3& a, const Vec3& b) {
  const double dx = a.x() - b.x(), dy = a.y() - b.y();
  return dx * dx + dy * dy;
}

// Adds a detection to the track's window and sets v_W: the filter's velocity if the window's
// least-squares slope is significant, else zero (tracker.hpp).
void update_reported_velocity(Track& tr, double t, const Vec3& p) {
  tr.window[static_cast<std::size_t>(tr.window_next)] = {t, p.x(), p.y()};
  tr.window_next = (tr.window_next + 1) % kVelocityWindow;
  tr.window_size = std::min(tr.window_size + 1, kVelocityWindow);
  tr.v_W = Vec3::Zero();
  const int n = tr.window_size;
  if (n < 4) return;  // two residual degrees of freedom per axis at least
  double mt = 0, mx = 0, my = 0;
  for (int i = 0; i < n; ++i) {
    const Track::Sample& s = tr.window[static_cast<std::size_t>(i)];
    mt += s.t, mx += s.x, my += s.y;
  }
  mt /= n, mx /= n, my /= n;
  double stt = 0, stx = 0, sty = 0;
  for (int i = 0; i < n; ++i) {
    const Track::Sample& s = tr.window[static_cast<std::size_t>(i)];
    stt += (s.t - mt) * (s.t - mt);
    stx += (s.t - mt) * (s.x - mx);
    sty += (s.t - mt) * (s.y - my);
  }
  if (!(stt > 0.0)) return;
  const double vx = stx / stt, vy = sty / stt;
  double res2 = 0;
  for (int i = 0; i < n; ++i) {
    const Track::Sample& s = tr.window[static_cast<std::size_t>(i)];
    const double ex = s.x - mx - vx * (s.t - mt), ey = s.y - my - vy * (s.t - mt);
    res2 += ex * ex + ey * ey;
  }
  // Residual variance per axis (n - 2 degrees of freedom each, d in all), and the slope's
  // variance. With the variance estimated from the same fit, |v|^2 / (2 var_v) follows F(2, d),
  // whose quantile has a closed form: P(F <= x) = 1 - (1 + 2x/d)^(-d/2).
  const double d = 2.0 * (n - 2);
  const double var_v = res2 / d / stt;
  const double f99 = 0.5 * d * (std::pow(1.0 - kVelocityConfidence, -2.0 / d) - 1.0);
  const double v2 = vx * vx + vy * vy;
  if (v2 > 2.0 * f99 * var_v) tr.v_W = tr.v_filter_W;
}

}  // namespace

Tracker::Tracker(const TrackerOptions& options) : options_(options) {
  const std::size_t cap = static_cast<std::size_t>(std::max(1, options.capacity));
  tracks_.resize(cap);
  // Detections per batch are bounded by the blob detector (kMaxBlobs per sensor); pairs by the
  // product with the tracks. Sized for 4 sensors' worth of blobs.
  constexpr std::size_t kMaxDetections = 1024;
  pairs_.reserve(kMaxDetections * cap);
  det_used_.resize(kMaxDetections);
  track_used_.resize(cap);
}

void Tracker::update(std::span<Detection> det, double t) {
  const std::size_t nd = std::min(det.size(), det_used_.size());
  // Drop tracks unseen for too long (keep order: ids stay sorted by age).
  std::size_t kept = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (t - tracks_[i].last_t <= options_.coast_s) tracks_[kept++] = tracks_[i];
  }
  count_ = kept;
  // Candidate pairs within the gate of each track's prediction.
  pairs_.clear();
  const double g2 = options_.gate_m * options_.gate_m;
  for (std::size_t k = 0; k < count_; ++k) {
    const Track& tr = tracks_[k];
    const Vec3 pred = tr.p_W + tr.v_filter_W * (t - tr.last_t);
    for (std::size_t i = 0; i < nd; ++i) {
      const double d2 = horizontal_d2(det[i].p_W, pred);
      if (d2 <= g2 && pairs_.size() < pairs_.capacity())
        pairs_.push_back({d2, static_cast<int>(i), static_cast<int>(k)});
    }
  }
  std::sort(pairs_.begin(), pairs_.end(), [](const Pair& a, const Pair& b) {
    return a.d2 != b.d2 ? a.d2 < b.d2 : (a.det != b.det ? a.det < b.det : a.track < b.track);
  });
  std::fill(det_used_.begin(), det_used_.begin() + static_cast<std::ptrdiff_t>(nd), 0);
  std::fill(track_used_.begin(), track_used_.begin() + static_cast<std::ptrdiff_t>(count_), 0);
  for (const Pair& p : pairs_) {
    if (det_used_[static_cast<std::size_t>(p.det)] ||
        track_used_[static_cast<std::size_t>(p.track)])
      continue;
    det_used_[static_cast<std::size_t>(p.det)] = 1;
    track_used_[static_cast<std::size_t>(p.track)] = 1;
    Track& tr = tracks_[static_cast<std::size_t>(p.track)];
    Detection& d = det[static_cast<std::size_t>(p.det)];
    const double dt = std::max(t - tr.last_t, 1e-6);
    const Vec3 pred = tr.p_W + tr.v_filter_W * dt;
    const Vec3 r = d.p_W - pred;
    tr.p_W = pred + options_.alpha * r;
    Vec3 v = tr.v_filter_W + (options_.beta / dt) * r;
    v.z() = 0.0;
    const double s = v.norm();
    if (s > options_.max_speed) v *= options_.max_speed / s;
    tr.v_filter_W = v;
    update_reported_velocity(tr, t, d.p_W);
    tr.radius = 0.7 * tr.radius + 0.3 * d.radius;
    tr.top_z = 0.7 * tr.top_z + 0.3 * d.top_z;
    tr.last_t = t;
    ++tr.hits;
    tr.confirmed = tr.confirmed || tr.hits >= options_.confirm_hits;
    d.track = tr.id;
  }
  // The rest: a second view of a track updated in this batch joins it; else a new track (or a
  // second view of one started in this batch).
  const std::size_t first_new = count_;
  for (std::size_t i = 0; i < nd; ++i) {
    if (det_used_[i]) continue;
    const Pair* best = nullptr;
    for (const Pair& p : pairs_) {
      if (p.det == static_cast<int>(i)) {
        best = &p;
        break;  // sorted by distance
      }
    }
    if (best == nullptr) {
      for (std::size_t k = first_new; k < count_; ++k) {
        const double r = std::max(tracks_[k].radius, det[i].radius);
        if (horizontal_d2(tracks_[k].p_W, det[i].p_W) < r * r) {
          det[i].track = tracks_[k].id;
          det_used_[i] = 1;
          break;
        }
      }
      if (det_used_[i]) continue;
    } else {
      Track& tr = tracks_[static_cast<std::size_t>(best->track)];
      tr.p_W = 0.5 * (tr.p_W + det[i].p_W);
      det[i].track = tr.id;
      continue;
    }
    if (count_ >= tracks_.size()) {
      det[i].track = -1;
      continue;
    }
    Track& tr = tracks_[count_++];
    tr = Track{};
    tr.id = next_id_++;
    tr.p_W = det[i].p_W;
    tr.radius = det[i].radius;
    tr.top_z = det[i].top_z;
    tr.last_t = t;
    tr.hits = 1;
    tr.confirmed = options_.confirm_hits <= 1;
    update_reported_velocity(tr, t, det[i].p_W);
    det[i].track = tr.id;
  }
}

}  // namespace cmasim::perception
