#include "cmasim/planner/verify/statistics.hpp"

#include <algorithm>
#include <map>

namespace cmasim::planner::verify {

void Range::add(double v) {
  if (count == 0) {
    min = max = v;
  } else {
    min = std::min(min, v);
    max = std::max(max, v);
  }
  mean += v;
  ++count;
}

void Range::finish() {
  if (count > 0) mean /= count;
}

std::vector<Summary> summarize(const std::vector<InstanceResult>& results) {
  std::map<int, std::vector<Summary>> by_count;
  for (const InstanceResult& r : results) {
    auto [it, inserted] = by_count.try_emplace(r.instance.obstacles);
    if (inserted)
      for (const Method m : kAllMethods) {
        Summary s;
        s.obstacles = r.instance.obstacles;
        s.method = m;
        it->second.push_back(s);
      }
    const MethodResult& astar = r.get(Method::AStar);
    const MethodResult& optimum = r.get(Method::Optimum);
    for (const MethodResult& mr : r.methods) {
      Summary& s = it->second[static_cast<std::size_t>(mr.method)];
      ++s.runs;
      if (mr.contact_ticks > 0) ++s.with_contact;
      if (!mr.reached) {
        if (is_cma(mr.method)) ++s.stalled;
        continue;
      }
      ++s.reached;
      s.length.add(mr.length);
      if (astar.reached && astar.length > 0)
        s.vs_astar.add(100.0 * (mr.length - astar.length) / astar.length);
      if (optimum.reached && optimum.length > 0)
        s.vs_optimum.add(100.0 * (mr.length - optimum.length) / optimum.length);
    }
  }
  std::vector<Summary> out;
  for (auto& [count, list] : by_count) {
    for (Summary& s : list) {
      s.length.finish();
      s.vs_astar.finish();
      s.vs_optimum.finish();
      out.push_back(s);
    }
  }
  return out;
}

int ordering_violations(const std::vector<InstanceResult>& results, double tolerance) {
  int bad = 0;
  for (const InstanceResult& r : results) {
    const MethodResult& a = r.get(Method::AStar);
    const MethodResult& t = r.get(Method::ThetaStar);
    const MethodResult& o = r.get(Method::Optimum);
    if (a.reached != t.reached || a.reached != o.reached) {
      ++bad;
      continue;
    }
    if (a.reached && (o.length > t.length + tolerance || t.length > a.length + tolerance)) ++bad;
  }
  return bad;
}

}  // namespace cmasim::planner::verify
