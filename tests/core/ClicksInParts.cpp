#include "ClicksInParts.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "base/VecMath.h"
#include "image/DistanceTransform.h"
#include "segmentation/LabelTable.h"

namespace osteo::test {
namespace {

double far(const Vec3& a, const Vec3& b) { return dot(sub(a, b), sub(a, b)); }

Vec3 mmOf(const Geometry& g, int64_t o) {
  return {double(o % g.dims[0]) * g.spacing[0], double((o / g.dims[0]) % g.dims[1]) * g.spacing[1],
          double(o / (g.dims[0] * g.dims[1])) * g.spacing[2]};
}

Index3 indexOf(const Geometry& g, int64_t o) { return {o % g.dims[0], (o / g.dims[0]) % g.dims[1], o / (g.dims[0] * g.dims[1])}; }

// Squared depth (mm^2) of each voxel inside label `value`.
std::vector<float> depthIn(const image::LabelVolume& ref, uint8_t value) {
  std::vector<uint8_t> outside(ref.data.size());
  for (size_t v = 0; v < outside.size(); ++v) outside[v] = ref.data[v] != value;
  return image::squaredDistanceMm(outside, ref.geom.dims, ref.geom.spacing);
}

}  // namespace

// At each part's deepest voxel instead of its middle, the bubbles crowded where the part met the
// vertebra's body (two of s0002's C3's three 3 voxels apart in it, none in its pillars). Bubbles in
// only some of a bone's parts lose the others in the race: the fronts of a neighbour seeded nearer
// reach them first.
std::vector<segmentation::Bubble> bubblesInParts(const image::LabelVolume& ref, int most) {
  const Geometry& g = ref.geom;
  std::vector<segmentation::Bubble> out;
  for (uint8_t value : segmentation::labelsIn(ref)) {
    const std::vector<float> depth = depthIn(ref, value);
    std::vector<int64_t> voxels;
    std::vector<Vec3> at;  // each voxel's position, mm
    for (size_t v = 0; v < ref.data.size(); ++v)
      if (ref.data[v] == value) {
        voxels.push_back(int64_t(v));
        at.push_back(mmOf(g, int64_t(v)));
      }
    std::vector<Vec3> centres{at[size_t(std::max_element(voxels.begin(), voxels.end(),
                                                         [&](int64_t a, int64_t b) { return depth[a] < depth[b]; }) -
                                        voxels.begin())]};
    while (int(centres.size()) < most) {
      double best = -1;
      Vec3 next{};
      for (const Vec3& p : at) {
        double nearest = std::numeric_limits<double>::max();
        for (const Vec3& c : centres) nearest = std::min(nearest, far(p, c));
        if (nearest > best) best = nearest, next = p;
      }
      centres.push_back(next);
    }
    std::vector<int> part(voxels.size());
    for (int round = 0; round < 20; ++round) {
      std::vector<Vec3> sum(centres.size(), Vec3{0, 0, 0});
      std::vector<int64_t> count(centres.size(), 0);
      for (size_t n = 0; n < voxels.size(); ++n) {
        const Vec3& p = at[n];
        int nearest = 0;
        for (int c = 1; c < int(centres.size()); ++c)
          if (far(p, centres[c]) < far(p, centres[nearest])) nearest = c;
        part[n] = nearest;
        for (int a = 0; a < 3; ++a) sum[nearest][a] += p[a];
        ++count[nearest];
      }
      for (size_t c = 0; c < centres.size(); ++c)
        if (count[c]) centres[c] = Vec3{sum[c][0] / count[c], sum[c][1] / count[c], sum[c][2] / count[c]};
    }
    for (int c = 0; c < int(centres.size()); ++c) {
      // The part's middle: its voxel nearest its centre among those at least 1.5 mm deep (all of
      // them in a part thinner than that).
      int64_t size = 0;
      float deepest = 0;
      for (size_t n = 0; n < voxels.size(); ++n)
        if (part[n] == c) ++size, deepest = std::max(deepest, depth[voxels[n]]);
      if (size < 50) continue;  // a sliver of a small bone, not a part
      const float deepEnough = std::min(deepest, 1.5f * 1.5f);
      int64_t middle = -1;
      double nearest = std::numeric_limits<double>::max();
      for (size_t n = 0; n < voxels.size(); ++n)
        if (part[n] == c && depth[voxels[n]] >= deepEnough && far(at[n], centres[c]) < nearest)
          nearest = far(at[n], centres[c]), middle = voxels[n];
      out.push_back({indexOf(g, middle), std::clamp(std::sqrt(double(depth[middle])), 1.5, 4.0), value});
    }
  }
  return out;
}

std::vector<segmentation::Bubble> nudged(const std::vector<segmentation::Bubble>& bubbles, const image::LabelVolume& ref,
                                         uint64_t seed, double mm) {
  const Geometry& g = ref.geom;
  std::mt19937_64 random(seed);
  std::normal_distribution<double> direction;
  std::uniform_real_distribution<double> distance(0, mm);
  std::map<uint8_t, std::vector<int64_t>> deepEnough;  // per bone, its voxels a click may land on
  std::vector<segmentation::Bubble> out;
  for (const auto& b : bubbles) {
    auto& targets = deepEnough[b.label];
    if (targets.empty()) {
      const std::vector<float> depth = depthIn(ref, b.label);
      float deepest = 0;
      for (size_t v = 0; v < depth.size(); ++v)
        if (ref.data[v] == b.label) deepest = std::max(deepest, depth[v]);
      for (size_t v = 0; v < depth.size(); ++v)
        if (ref.data[v] == b.label && depth[v] >= std::min(deepest, 1.5f * 1.5f)) targets.push_back(int64_t(v));
    }
    Vec3 d{direction(random), direction(random), direction(random)};
    const double length = std::sqrt(dot(d, d)), by = distance(random);
    Vec3 aim = mmOf(g, g.offset(b.center[0], b.center[1], b.center[2]));
    for (int a = 0; a < 3; ++a) aim[a] += d[a] / length * by;
    const int64_t landed = *std::min_element(targets.begin(), targets.end(), [&](int64_t x, int64_t y) {
      return far(mmOf(g, x), aim) < far(mmOf(g, y), aim);
    });
    out.push_back({indexOf(g, landed), b.radiusMm, b.label});
  }
  return out;
}

std::string bubbleArgs(const std::vector<segmentation::Bubble>& bubbles) {
  std::string args;
  for (const auto& b : bubbles)
    args += " --bubble " + std::to_string(b.center[0]) + "," + std::to_string(b.center[1]) + "," +
            std::to_string(b.center[2]) + "," + std::to_string(b.radiusMm) + "," + std::to_string(int(b.label));
  return args;
}

}  // namespace osteo::test
