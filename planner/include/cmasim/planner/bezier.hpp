#pragma once
// Bezier curves of order k (k + 1 control points), P(t) = sum_i C(k,i) (1-t)^(k-i) t^i P_i.
#include <span>

#include "cmasim/planner/types.hpp"

namespace cmasim::planner {

inline constexpr int kMaxBezierOrder = 8;

// Binomial coefficient C(n, i) for n <= 62.
double binomial(int n, int i);

// Bernstein weights C(k,i) (1-t)^(k-i) t^i for i = 0..k into w[0..k] (k <= kMaxBezierOrder).
void bernstein_weights(int k, double t, double* w);

// The point of the curve with control points P (order = P.size() - 1) at t in [0, 1].
Vec3 bezier_point(std::span<const Vec3> P, double t);

}  // namespace cmasim::planner
