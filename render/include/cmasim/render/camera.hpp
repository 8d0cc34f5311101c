#pragma once
// Cameras: where the renderer looks from. Frames: W is the world (z up); C is the camera's
// optical frame (x right, y down, z forward along the optical axis, as OpenCV/ROS use it).
// Pixel coordinates are continuous: pixel (i, j) covers [i, i+1) x [j, j+1), x right, y down.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::render {

enum class Projection : std::uint8_t { Perspective, Orthographic };

struct Camera {
  Projection projection = Projection::Perspective;
  Vec3 eye_W = Vec3(0.0, -10.0, 5.0);
  Vec3 target_W = Vec3::Zero();
  Vec3 up_W = Vec3::UnitZ();        // must not be parallel to the viewing direction
  double fov_y_deg = 60.0;          // perspective: vertical field of view
  double ortho_half_height = 10.0;  // orthographic: half the visible height [m]
  double near_m = 0.05;
  double far_m = 200.0;
};

// Pinhole intrinsics for an image of width x height pixels: u = cx + fx X/Z, v = cy + fy Y/Z
// with (X, Y, Z) in C. For an orthographic camera, fx = fy are pixels per metre and
// u = cx + fx X, v = cy + fy Y.
struct Intrinsics {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  int width = 0, height = 0;
};

Intrinsics intrinsics(const Camera& cam, int width, int height);

// Pose of the optical frame C in W (rotation columns: x right, y down, z forward).
Eigen::Isometry3d pose_WC(const Camera& cam);
// OpenGL matrices: world -> eye (looking down -z) and eye -> clip.
Eigen::Matrix4d view_matrix(const Camera& cam);
Eigen::Matrix4d projection_matrix(const Camera& cam, double aspect);

struct PixelHit {
  double u = 0.0, v = 0.0;  // continuous pixel coordinates
  double z_m = 0.0;         // Z-depth [m]
};
// Where a world point lands; nullopt if it is behind the camera (perspective).
std::optional<PixelHit> project(const Camera& cam, int width, int height, const Vec3& p_W);

// Built-in cameras. `aspect` = width / height.
Camera overview_camera(const WorldSpec& spec, double aspect);  // whole arena, perspective
Camera top_camera(const WorldSpec& spec, double aspect);       // straight down, orthographic
Camera follow_camera(const WorldSpec& spec, const SimState& state, int community, double aspect);
Camera spec_camera(const WorldSpec& spec, const CameraSpec& cs);

// A camera chosen by name, resolved once. Names: "overview", "top", "follow" (first community),
// "follow:<community>", or the name of a camera in spec.render.cameras.
struct CameraRef {
  enum class Kind : std::uint8_t { Overview, Top, Follow, Spec } kind = Kind::Overview;
  int index = 0;  // community for Follow, spec.render.cameras index for Spec
};
std::optional<CameraRef> find_camera(const WorldSpec& spec, std::string_view name);
// Every name find_camera accepts (for help texts and error messages).
std::vector<std::string> camera_names(const WorldSpec& spec);
Camera make_camera(const WorldSpec& spec, const SimState& state, const CameraRef& ref,
                   double aspect);

}  // namespace cmasim::render
