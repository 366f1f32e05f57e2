#include "surface/Untangle.h"

#include <algorithm>
#include <set>

#include "surface/MeshTopology.h"
#include "surface/Validation.h"

namespace osteo::surface {

UntangleReport untangle(Surface& s, const Surface& reference, int rounds) {
  UntangleReport r;
  std::vector<std::vector<int32_t>> nbr;  // made on the first crossing found
  std::set<std::pair<int32_t, int32_t>> inherent;  // crossings of the reference itself
  for (int round = 0;; ++round) {
    auto pairs = intersectingTriangles(s);
    if (round == 0 && !pairs.empty())
      for (auto pr : intersectingTriangles(reference)) inherent.insert(pr);
    std::erase_if(pairs, [&](auto pr) { return inherent.count(pr) > 0; });
    r.remainingPairs = int64_t(pairs.size());
    if (pairs.empty() || round > rounds) break;
    if (nbr.empty()) nbr = nodeNeighbours(s);
    std::vector<int32_t> region;
    for (auto [a, b] : pairs)
      for (int32_t t : {a, b})
        for (int32_t v : s.triangles[t]) {
          region.push_back(v);
          region.insert(region.end(), nbr[v].begin(), nbr[v].end());
        }
    std::sort(region.begin(), region.end());
    region.erase(std::unique(region.begin(), region.end()), region.end());
    const double keep = round == rounds ? 0.0 : 0.5;
    for (int32_t v : region)
      for (int a = 0; a < 3; ++a) s.points[v][a] = reference.points[v][a] + keep * (s.points[v][a] - reference.points[v][a]);
    r.movedNodes += int64_t(region.size());
    r.rounds = round + 1;
  }
  return r;
}

}  // namespace osteo::surface
