#pragma once
// Renderer: draws a read-only WorldSpec + SimState with OpenGL (OSMesa) into an RGBA image and
// a Z-depth image. Meshes are uploaded once at construction; each frame is a handful of
// instanced draws. Shading is Lambert with one directional light, two-sided.
//
// Scene: the arena (floor with a 1 m grid, faint walls seen from inside: a wall between the
// camera and the room is not drawn), obstacles from their shapes, drones from their model's
// mesh (or a flat disc of the collision radius), coloured by community, their trails and goals.
#include <memory>

#include "cmasim/render/camera.hpp"
#include "cmasim/render/image.hpp"
#include "cmasim/render/trails.hpp"
#include "cmasim/spec/sim_state.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::render {

struct RenderOptions {
  bool arena = true;  // floor, grid, walls
  bool drones = true;
  bool trails = true;
  bool goals = true;
  int trail_points = 300;         // per drone
  double trail_interval_s = 0.1;  // simulated time between trail points
  // Drones smaller on screen than this radius [px] are drawn enlarged about their centre, so a
  // 12 cm drone stays visible in a 24 m room. 0: true size (what a depth sensor needs).
  double min_drone_px = 0.0;
};

// RGB in [0, 1] of community c (a fixed palette, repeating).
Eigen::Vector3f community_color(int c);

class Renderer {
 public:
  // Creates the GL context and uploads all meshes. Throws RenderError.
  explicit Renderer(const WorldSpec& spec, const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws `state` from `cam` into a width x height frame. Does not allocate after the first
  // frame of a given size. Obstacles/drones missing from state are drawn at their spec pose.
  void render(const SimState& state, const Camera& cam, int width, int height);
  // The last frame: colour (rows top-down) and Z-depth [m] (rows top-down, 0 = no return).
  void read_color(RgbaImage& out) const;
  const std::uint8_t* color_data() const;  // width * height * 4, rows top-down
  void read_depth(DepthImage& out);
  // Trail history, fed by whoever shows states to the renderer (e.g. FrameRecorder).
  Trails& trails() { return trails_; }
  const char* gl_renderer_name() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Trails trails_;
};

}  // namespace cmasim::render
