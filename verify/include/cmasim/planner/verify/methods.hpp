#pragma once
// Runs every planner of the study on one instance: CMA (our `cma` and the published
// `cma-paper`, each with the paper's optimizations on and off) in the kinematic 2D mode, A*,
// Theta* and the visibility-graph optimum, all with the obstacles grown by the same clearance.
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "cmasim/planner/grid2d/grid_search.hpp"
#include "cmasim/planner/verify/protocol.hpp"

namespace cmasim::planner::verify {

enum class Method : std::uint8_t { Cma, CmaRaw, CmaPaper, CmaPaperRaw, AStar, ThetaStar, Optimum };
inline constexpr std::array<Method, 7> kAllMethods = {
    Method::Cma,   Method::CmaRaw,    Method::CmaPaper, Method::CmaPaperRaw,
    Method::AStar, Method::ThetaStar, Method::Optimum};
std::string_view to_string(Method method);
bool is_cma(Method method);

struct MethodResult {
  Method method = Method::AStar;
  bool reached = false;      // a path to the goal exists (CMA: the vehicle arrived in time)
  double length = 0.0;       // [cm]; meaningful only when reached
  int ticks = 0;             // CMA: planner ticks run
  int stall_ticks = 0;       // CMA: ticks spent Stalled or Escaping
  int contact_ticks = 0;     // CMA: path points inside an obstacle grown by the clearance
  std::vector<Vec2> path_F;  // [cm], when asked for
};

struct InstanceResult {
  Instance instance;
  std::vector<MethodResult> methods;  // in kAllMethods order
  const MethodResult& get(Method m) const { return methods[static_cast<std::size_t>(m)]; }
};

// The CMA configs the study compares: `cma` / `cma-paper` defaults (planar), "raw" without
// interpolation and Bezier smoothing. CMA runs at 1 field cm = 0.1 m: the paper's field is the
// default 24 x 18 m arena at 1:10, the scale the planner's SI defaults are tuned for.
PlannerConfig cma_config(Method method, const ProtocolOptions& options);

// The obstacles as every planner sees them: squares grown by the clearance.
std::vector<grid2d::ConvexPolygon> grown_obstacles(const Instance& instance,
                                                   const ProtocolOptions& options);

// The grid the grid planners search (options.cell), and the start and goal cells.
grid2d::OccupancyGrid instance_grid(const Instance& instance, const ProtocolOptions& options);

MethodResult run_method(Method method, const Instance& instance, const ProtocolOptions& options,
                        bool keep_path);

// CMA in kinematic planar mode around arbitrary boxes (centre, half sizes) [cm].
struct BoxObstacle {
  Vec2 center_F;
  Vec2 half_F;
};
// A path point in contact with the box: inside it, or nearer than `clearance` to it (inside the
// box grown by the clearance, exactly: a rounded box). What MethodResult::contact_ticks counts,
// and what the field figures mark.
bool in_contact(const Vec2& p_F, const BoxObstacle& box, double clearance);
MethodResult run_cma(const PlannerConfig& config, std::span<const BoxObstacle> boxes,
                     const Vec2& start_F, const Vec2& goal_F, const Vec2& field_F, double clearance,
                     const ProtocolOptions& options, bool keep_path);

InstanceResult run_instance(const Instance& instance, const ProtocolOptions& options,
                            bool keep_paths);

}  // namespace cmasim::planner::verify
