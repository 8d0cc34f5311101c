#pragma once
// The paper's Algorithm 8, generalised: depth slices per class combined as binary masks
// (Eq. 6: Image_{Z+dZ} AND Image_{Z-dZ}, i.e. near <= depth <= far), connected components with
// their centroid, area and median depth, and back-projection (Eq. 7-8) into the world frame.
//
// It sees a depth frame, the sensor's pose and intrinsics, the empty room (a known map), and
// the drones' own positions (each drone knows where it is; its pixels are removed from the
// classes, as a robot's self-filter does). Nothing else: no simulated obstacle.
//
// Masks: a pixel is foreground if it has a return and lies at least
//   background_margin(Z) = 0.02 m + 3 Z^2 / C   (three quantisation steps)
// in front of the empty room. Components are 8-connected. A vehicle blob whose bounding box
// touches an obstacle blob's (within 5 px) is that obstacle's side face and is dropped. All buffers
// are sized at construction (at most kMaxBlobs blobs per class per frame, larger ones first);
// detect() allocates nothing.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cmasim/perception/kinect.hpp"
#include "cmasim/planner/types.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::perception {

enum class BlobClass : std::uint8_t { Obstacle = 0, Vehicle = 1 };
inline constexpr int kBlobClasses = 2;
const char* to_string(BlobClass c);

struct Blob {
  BlobClass cls = BlobClass::Obstacle;
  double u = 0.0, v = 0.0;  // centroid of all its pixels (Algorithm 8), continuous pixels
  int area_px = 0;          // pixels in the component (as seen, never completed)
  double depth = 0.0;       // median Z-depth of its pixels [m]
  double area_m2 = 0.0;     // area converted at the median depth: area Z^2 / (fx fy)
  // The nearest surface: the pixels within the top band (top_band(), from the 5th percentile of
  // the depths) of the blob's top; their centroid and mean depth. For a column this is its top
  // face, for a ball the cap around its top point: either way straight above the object's axis,
  // where the whole blob's centroid (which includes the side faces seen off the optical axis)
  // is not.
  double top_u = 0.0, top_v = 0.0;  // continuous pixels
  double top_depth = 0.0;           // [m]
  Vec3 p_C = Vec3::Zero();          // the top's centroid back-projected at top_depth (Eq. 8), in C
  Vec3 p_W = Vec3::Zero();          // the same in W: the object's top, above its axis
  bool touches_border = false;      // the component reaches the image edge: it may be cut off
  // Cut by one image edge: the centroids and the area were completed (complete_cut_region).
  bool completed = false;
  int min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // bounding box, pixels
};

// A region of a blob (its centroid u, v in continuous pixels, its area in any unit, and its
// bounding box of pixels min..max) cut off by one image edge: it touches the edge x = 0 or
// x = w - 1 (or y) and is shorter across that edge (e.g. max_x - min_x + 1) than along it. It is
// completed as an object as wide across the edge as along it (a disc, or a square aligned with
// the image): the centroid coordinate across the edge moves to the bounding box's inner side
// minus half that width, and the area grows by the ratio of the full to the visible extent
// (exact for a half disc and for an aligned square). Returns false, changing nothing, for a
// region that is whole, cut at a corner, or not shorter across the edge. w, h: the image size.
bool complete_cut_region(double& u, double& v, double& area, int min_x, int min_y, int max_x,
                         int max_y, int w, int h);

// The depth band [m] above a blob's 5th-percentile depth z that counts as its top surface: 5 mm
// for an ideal sensor, three quantisation steps (3 z^2 / C) for a realistic one.
double top_band(SensorNoise noise, double z);

// Which pixel-to-metre conversion the area uses.
enum class AreaDepth : std::uint8_t {
  Blob,   // at the blob's median depth (the default)
  Fixed,  // at a fixed depth, e.g. the floor's, as a calibration in one plane would
};

class BlobDetector {
 public:
  static constexpr int kMaxBlobs = 256;

  BlobDetector(const SensorSpec& sensor, const Intrinsics& k, const Eigen::Isometry3d& T_WC,
               std::vector<float> background);
  ~BlobDetector();
  BlobDetector(const BlobDetector&) = delete;
  BlobDetector& operator=(const BlobDetector&) = delete;

  // Finds the blobs of every enabled class in `depth` (width x height, [m], 0 = no return).
  // `self` are the drones' own bodies (centre, radius): their pixels leave the obstacle class.
  // Returns the blobs, valid until the next call: obstacles first, then vehicles.
  std::span<const Blob> detect(std::span<const float> depth,
                               std::span<const planner::AgentState> self);

  // Whether blobs cut off by the image edge are completed (complete_cut_region; default on).
  void set_complete_cut_blobs(bool on) { complete_cut_ = on; }
  // For tests and the paper-like Fig. 12 surface.
  void set_area_depth(AreaDepth mode, double depth_m = 0.0) {
    area_mode_ = mode;
    area_depth_ = depth_m;
  }
  // The class mask of the last detect() (width * height bytes, 255 = in), for tests.
  std::span<const std::uint8_t> mask(BlobClass c) const;
  int overflow() const { return overflow_; }  // components dropped beyond kMaxBlobs, last frame

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  AreaDepth area_mode_ = AreaDepth::Blob;
  double area_depth_ = 0.0;
  bool complete_cut_ = true;
  int overflow_ = 0;
};

// Connected components (8-connected) of a binary mask with statistics, into preallocated
// storage. Exposed for tests (checked against OpenCV's connectedComponentsWithStats).
//
// It labels runs (maximal horizontal stretches of set pixels), not pixels: the cost follows the
// set pixels, and a mask row without any is skipped eight bytes at a time. Components are
// numbered 1..count() in the raster order of their first pixel.
class ComponentLabeler {
 public:
  struct Component {
    int area = 0;
    double sum_x = 0.0, sum_y = 0.0;  // of pixel indices
    int min_x = 0, min_y = 0, max_x = 0, max_y = 0;
  };
  struct Run {
    int y = 0, x0 = 0, x1 = 0;  // pixels x0..x1 of row y
    int label = 0;              // its component, 1..count()
  };
  ComponentLabeler(int width, int height);
  // Labels `mask` (nonzero = in).
  int label(const std::uint8_t* mask);
  int count() const { return count_; }
  // The runs of the last label(), in raster order.
  std::span<const Run> runs() const { return {runs_.data(), run_count_}; }
  // The label image of the last label(): 0 for background, 1..count() otherwise (drawn from the
  // runs on the first call after label()).
  const std::vector<int>& labels() const;
  const Component& component(int label) const {
    return components_[static_cast<std::size_t>(label)];
  }

 private:
  int find(int a);
  int width_, height_, count_ = 0;
  std::vector<Run> runs_;
  std::size_t run_count_ = 0;
  std::vector<int> parent_;
  std::vector<int> final_;
  std::vector<Component> components_;
  mutable std::vector<int> labels_;
  mutable bool labels_drawn_ = false;
};

}  // namespace cmasim::perception
