#include <algorithm>
#include <cmath>
#include <limits>

#include "cmasim/planner/guidance.hpp"
#include "cmasim/planner/obstacle_geometry.hpp"

namespace cmasim::planner {
namespace {

// Cells along one axis of length `len` [m]: at least one, so that a thin arena still has a layer.
double cells_along(double len, double cell) {
  return std::max(1.0, std::ceil(len / cell - 1e-9));
}

}  // namespace

std::string GuidanceGrid::reset(const Vec3& origin_W, double cell, int nx, int ny, int nz,
                                bool planar) {
  blocked_.clear();
  nx_ = ny_ = nz_ = 0;
  if (!(cell > 0.0) || !std::isfinite(cell)) return "the guidance cell must be a positive size";
  if (nx < 1 || ny < 1 || nz < 1 || (planar && nz != 1))
    return "the guidance grid needs at least one cell along each axis";
  const double total = static_cast<double>(nx) * ny * nz;
  if (total > static_cast<double>(kMaxGuidanceCells))
    return "the guidance grid would have " + std::to_string(static_cast<long long>(total)) +
           " cells, more than the limit of " + std::to_string(kMaxGuidanceCells) +
           "; use a larger guidance_cell";
  origin_W_ = origin_W;
  cell_ = cell;
  nx_ = nx;
  ny_ = ny;
  nz_ = nz;
  planar_ = planar;
  blocked_.assign(static_cast<std::size_t>(total), 0);
  return {};
}

std::string GuidanceGrid::build(const ArenaBounds& arena,
                                std::span<const ObstacleState> static_obstacles, double cell,
                                double inflate, double hard, bool planar, bool grow_arena) {
  const Vec3 extent = arena.max_W - arena.min_W;
  if (!(cell > 0.0) || !std::isfinite(cell)) return "the guidance cell must be a positive size";
  const double fx = cells_along(extent.x(), cell), fy = cells_along(extent.y(), cell),
               fz = planar ? 1.0 : cells_along(extent.z(), cell);
  if (!(fx * fy * fz <= static_cast<double>(kMaxGuidanceCells)))
    return "the guidance grid of the arena " + std::to_string(extent.x()) + " x " +
           std::to_string(extent.y()) + " x " + std::to_string(extent.z()) + " m at " +
           std::to_string(cell) + " m would have more than " + std::to_string(kMaxGuidanceCells) +
           " cells; use a larger guidance_cell";
  std::string err = reset(arena.min_W, cell, static_cast<int>(fx), static_cast<int>(fy),
                          static_cast<int>(fz), planar);
  if (!err.empty()) return err;
  inflate_ = inflate;
  // Hard where the centre is nearer than the radius less half a cell, so that a gap the vehicle
  // fits through stays open on the grid wherever it lies against the cells (one narrower by less
  // than half a cell may stay open too: the reactive layer keeps the surfaces); and at least
  // within half a cell, so that a wall thinner than a cell never vanishes between centres.
  const double hard_cut = std::max(hard - 0.5 * cell, 0.5 * cell);
  const auto mark = [&](std::int64_t i, double d) {
    std::uint8_t& v = blocked_[static_cast<std::size_t>(i)];
    if (d <= 0.0 || d < hard_cut)
      v = kHard;
    else if (d < inflate && v == kFree)
      v = kSoft;
  };

  // The arena: a cell whose centre is within `inflate` of a face (planar: of a wall) or outside.
  for (std::int64_t i = 0; grow_arena && i < size(); ++i) {
    const Vec3 c = centre_W(i);
    double d = std::min({c.x() - arena.min_W.x(), arena.max_W.x() - c.x(), c.y() - arena.min_W.y(),
                         arena.max_W.y() - c.y()});
    if (!planar) d = std::min({d, c.z() - arena.min_W.z(), arena.max_W.z() - c.z()});
    mark(i, d);
  }
  // Each static obstacle marks the cells of its world-aligned bounding box, grown by `inflate`.
  for (const ObstacleState& o : static_obstacles) {
    const Eigen::Matrix3d R = o.q_WO.toRotationMatrix().cwiseAbs();
    const Vec3 half = R * o.half_extents_O + Vec3::Constant(inflate + 0.5 * cell);
    const Vec3 lo = (o.p_W - half - origin_W_) / cell, hi = (o.p_W + half - origin_W_) / cell;
    const int x0 = std::max(0, static_cast<int>(std::floor(lo.x())));
    const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor(hi.x())));
    const int y0 = std::max(0, static_cast<int>(std::floor(lo.y())));
    const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor(hi.y())));
    const int z0 = planar ? 0 : std::max(0, static_cast<int>(std::floor(lo.z())));
    const int z1 = planar ? 0 : std::min(nz_ - 1, static_cast<int>(std::floor(hi.z())));
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const std::int64_t i = index(x, y, z);
          if (blocked_[static_cast<std::size_t>(i)] == kHard) continue;
          mark(i, distance_to_shape(o, centre_W(i), 1.0, planar));
        }
  }
  return {};
}

std::int64_t GuidanceGrid::cell_of(const Vec3& p_W) const {
  if (blocked_.empty()) return -1;
  const Vec3 u = (p_W - origin_W_) / cell_;
  if (!u.allFinite()) return -1;
  const double fx = std::floor(u.x()), fy = std::floor(u.y());
  const double fz = planar_ ? 0.0 : std::floor(u.z());
  if (fx < 0 || fy < 0 || fz < 0 || fx >= nx_ || fy >= ny_ || fz >= nz_) return -1;
  return index(static_cast<int>(fx), static_cast<int>(fy), static_cast<int>(fz));
}

Vec3 GuidanceGrid::centre_W(std::int64_t i) const {
  int x, y, z;
  coords(i, &x, &y, &z);
  return origin_W_ + cell_ * Vec3(x + 0.5, y + 0.5, planar_ ? 0.5 : z + 0.5);
}

bool GuidanceGrid::line_of_sight(const Vec3& a_W, const Vec3& b_W, bool hard_only) const {
  // Amanatides & Woo's traversal in cell units. Where the segment crosses two or three cell
  // boundaries at once (an edge or a corner), every cell around that point is checked.
  const int dims = planar_ ? 2 : 3;
  Vec3 a = (a_W - origin_W_) / cell_, b = (b_W - origin_W_) / cell_;
  if (planar_) a.z() = b.z() = 0.5;
  if (!a.allFinite() || !b.allFinite()) return false;
  if (planar_) return line_of_sight_planar(a.x(), a.y(), b.x(), b.y(), hard_only);
  int c[3], end[3], step[3];
  double t_max[3], t_delta[3];
  const Vec3 d = b - a;
  for (int k = 0; k < 3; ++k) {
    c[k] = static_cast<int>(std::floor(a[k]));
    end[k] = static_cast<int>(std::floor(b[k]));
    if (k >= dims || d[k] == 0.0) {
      step[k] = 0;
      t_max[k] = t_delta[k] = std::numeric_limits<double>::infinity();
      continue;
    }
    step[k] = d[k] > 0.0 ? 1 : -1;
    const double next = d[k] > 0.0 ? std::floor(a[k]) + 1.0 : std::floor(a[k]);
    t_max[k] = (next - a[k]) / d[k];
    t_delta[k] = std::abs(1.0 / d[k]);
  }
  const auto stop = [&](int x, int y, int z) {
    return !inside(x, y, z) || stops(index(x, y, z), hard_only);
  };
  if (stop(c[0], c[1], c[2])) return false;
  constexpr double kTie = 1e-9;
  const int lim[3] = {nx_, ny_, nz_};
  const std::int64_t stride[3] = {1, nx_, static_cast<std::int64_t>(nx_) * ny_};
  std::int64_t idx = index(c[0], c[1], c[2]);
  const std::int64_t end_idx = inside(end[0], end[1], end[2]) ? index(end[0], end[1], end[2]) : -1;
  const int budget = std::abs(end[0] - c[0]) + std::abs(end[1] - c[1]) + std::abs(end[2] - c[2]);
  for (int n = 0; n <= budget + 3; ++n) {
    if (idx == end_idx) return true;
    int k = t_max[0] < t_max[1] ? 0 : 1;
    if (t_max[2] < t_max[k]) k = 2;
    const double t = t_max[k];
    if (!(t <= 1.0)) return true;
    const bool tie = (k != 0 && t_max[0] <= t + kTie) || (k != 1 && t_max[1] <= t + kTie) ||
                     (k != 2 && t_max[2] <= t + kTie);
    if (!tie) {  // through a face: the one cell beyond it
      c[k] += step[k];
      if (c[k] < 0 || c[k] >= lim[k]) return false;
      idx += step[k] * stride[k];
      t_max[k] += t_delta[k];
      if (stops(idx, hard_only)) return false;
      continue;
    }
    // Through an edge or a corner: every cell the segment touches at this point.
    bool cross[3];
    for (int j = 0; j < 3; ++j) cross[j] = t_max[j] <= t + kTie;
    for (int mask = 1; mask < 8; ++mask) {
      bool ok = true;
      int q[3];
      for (int j = 0; j < 3; ++j) {
        const bool use = (mask >> j) & 1;
        if (use && !cross[j]) ok = false;
        q[j] = c[j] + (use ? step[j] : 0);
      }
      if (ok && stop(q[0], q[1], q[2])) return false;
    }
    for (int j = 0; j < 3; ++j)
      if (cross[j]) {
        c[j] += step[j];
        t_max[j] += t_delta[j];
      }
    idx = index(c[0], c[1], c[2]);
  }
  return true;
}

}  // namespace cmasim::planner

namespace cmasim::planner {

bool GuidanceGrid::line_of_sight_planar(double ax, double ay, double bx, double by,
                                        bool hard_only) const {
  // The same traversal as line_of_sight's in the plane z = 0 (the planner's planar mode, and
  // every Moving AI map): two axes, and at a corner the three cells around it. About half the
  // time of the general one, which is most of what a large map's field costs.
  int cx = static_cast<int>(std::floor(ax)), cy = static_cast<int>(std::floor(ay));
  const int ex = static_cast<int>(std::floor(bx)), ey = static_cast<int>(std::floor(by));
  const auto stop = [&](int x, int y) {
    return x < 0 || y < 0 || x >= nx_ || y >= ny_ ||
           stops(static_cast<std::int64_t>(y) * nx_ + x, hard_only);
  };
  if (stop(cx, cy)) return false;
  const double dx = bx - ax, dy = by - ay;
  constexpr double kInfT = std::numeric_limits<double>::infinity();
  const int sx = dx > 0.0 ? 1 : dx < 0.0 ? -1 : 0;
  const int sy = dy > 0.0 ? 1 : dy < 0.0 ? -1 : 0;
  double tx = sx == 0 ? kInfT : ((dx > 0.0 ? std::floor(ax) + 1.0 : std::floor(ax)) - ax) / dx;
  double ty = sy == 0 ? kInfT : ((dy > 0.0 ? std::floor(ay) + 1.0 : std::floor(ay)) - ay) / dy;
  const double dtx = sx == 0 ? kInfT : std::abs(1.0 / dx);
  const double dty = sy == 0 ? kInfT : std::abs(1.0 / dy);
  const bool end_inside = ex >= 0 && ey >= 0 && ex < nx_ && ey < ny_;
  constexpr double kTie = 1e-9;
  const int budget = std::abs(ex - cx) + std::abs(ey - cy);
  for (int n = 0; n <= budget + 3; ++n) {
    if (end_inside && cx == ex && cy == ey) return true;
    const bool along_x = tx < ty;
    const double t = along_x ? tx : ty;
    if (!(t <= 1.0)) return true;
    const bool tie = along_x ? ty <= t + kTie : tx <= t + kTie;
    if (!tie) {  // through an edge: the one cell beyond it
      if (along_x) {
        cx += sx;
        if (cx < 0 || cx >= nx_) return false;
        tx += dtx;
      } else {
        cy += sy;
        if (cy < 0 || cy >= ny_) return false;
        ty += dty;
      }
      if (stops(static_cast<std::int64_t>(cy) * nx_ + cx, hard_only)) return false;
      continue;
    }
    // Through a corner: the three cells around it beyond this one.
    if (stop(cx + sx, cy) || stop(cx, cy + sy) || stop(cx + sx, cy + sy)) return false;
    cx += sx;
    cy += sy;
    tx += dtx;
    ty += dty;
  }
  return true;
}

}  // namespace cmasim::planner
