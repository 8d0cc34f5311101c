#pragma once
// The paper's Fig. 12: the area an overhead Kinect observes for a 5 x 5 cm obstacle placed at
// each cell of a grid over the 240 x 180 cm field, as a ratio to the true 25 cm^2.
//
// Why it grows toward the periphery: off the optical axis the camera also sees the obstacle's
// side faces facing the axis, down to the obstacle slice's far edge Ze. A side face at
// x = |X| - s/2, seen from depth Zt (the top) to Ze and converted to metres at Zt, covers
// s (|X| - s/2)(1 - Zt^2/Ze^2) / 2, so (exact for |X|, |Y| >= s/2, X, Y the obstacle's offset
// from the optical axis):
//   A / s^2 = 1 + ((|X| - s/2)+ + (|Y| - s/2)+) (1 - Zt^2/Ze^2) / (2 s)
// The issue's form 1 + (|X| + |Y|)/(2s) (1 - Zt^2/Ze^2) drops the s/2 terms (it is the same for
// |X|, |Y| >> s and at most 1 - Zt^2/Ze^2 = 0.030 larger). The "paper-like" variant adds edge
// fattening and converts pixels at the floor's depth (2.10 m) instead of the blob's.
#include <vector>

namespace cmasim::perception {

struct Figure12Options {
  double cell = 0.20;       // grid pitch [m]; cells centred on the field (12 x 9 at 20 cm)
  int subpixel = 4;         // placements per axis within one pixel's footprint, averaged
  bool paper_like = false;  // edge fattening + floor-depth conversion
  int edge_fattening_px = 1;
};

struct Figure12Cell {
  double x = 0.0, y = 0.0;  // obstacle centre on the field [m]
  double X = 0.0, Y = 0.0;  // offset from the optical axis, camera x / y [m]
  bool in_view = false;     // the obstacle's whole silhouette (top to slice edge) is in the image
  bool detected = false;    // a blob was found at every placement
  double ratio = 0.0;       // observed area / true area, mean over placements
  double analytic = 0.0;    // the exact form above
  double issue_form = 0.0;  // the issue's form
};

std::vector<Figure12Cell> figure12(const Figure12Options& options);

// 1 + ((|X| - s/2)+ + (|Y| - s/2)+)(1 - zt^2/ze^2)/(2s), and the issue's form.
double figure12_exact(double X, double Y, double s, double zt, double ze);
double figure12_issue_form(double X, double Y, double s, double zt, double ze);

}  // namespace cmasim::perception
