#include "segmentation/SpeedField.h"

#include <algorithm>
#include <cmath>

#include "base/Memory.h"

namespace osteo::segmentation {

SpeedField::SpeedField(SpeedSource source, const SnakeParams& p)
    : curvatureWeight_(float(p.curvature)), blocked_(float(-p.propagation)) {
  constexpr int kScale = 32767;
  prob_.resize(65536);
  if (auto* map = std::get_if<image::FloatVolume>(&source)) {
    grid_ = map->geom;
    code_ = convertReleasing<int16_t>(std::move(map->data), [](float v) {
      // not finite or out of range: clamped (a NaN is no bone)
      const float c = !(v >= -1.0f) ? -1.0f : v > 1.0f ? 1.0f : v;
      return int16_t(std::lround(c * float(kScale)));
    });
    values_ = code_.data();
    stride_[0] = grid_.dims[0];
    stride_[1] = grid_.dims[0] * grid_.dims[1];
    for (int v = -32768; v < 32768; ++v) prob_[size_t(v + 32768)] = float(std::max(v, -kScale)) / float(kScale);
  } else {
    const ScanRegion& r = std::get<ScanRegion>(source);
    scan_ = r.scan;
    grid_ = image::cropGeometry(scan_->geom, r.box);
    const Geometry& g = scan_->geom;
    values_ = scan_->data.data();
    base_ = g.offset(r.box.lo[0], r.box.lo[1], r.box.lo[2]);
    stride_[0] = g.dims[0];
    stride_[1] = g.dims[0] * g.dims[1];
    for (int v = -32768; v < 32768; ++v) prob_[size_t(v + 32768)] = float(intensityRegionValue(r.region, double(v)));
  }
  auto table = [&](double weight, double exponent, bool keepSign) {
    std::vector<float> t(prob_.size());
    for (size_t c = 0; c < t.size(); ++c) {
      const double v = prob_[c], m = exponent == 1 ? std::abs(v) : std::pow(std::abs(v), exponent);
      t[c] = float(weight * (keepSign ? std::copysign(m, v) : m));
    }
    return t;
  };
  prop_ = table(p.propagation, p.propagationExponent, true);
  if (p.curvatureExponent != 0) curv_ = table(p.curvature, p.curvatureExponent, false);
  if (p.advection != 0) adv_ = table(p.advection, p.advectionExponent, true);
}

namespace {

// Whether the sphere of bubble b (its centre voxel at least) holds a voxel where the map is above 0.
bool onBone(const SpeedField& f, const Bubble& b, const Index3& shift) {
  const Geometry& g = f.grid();
  Index3 lo, hi;
  for (int a = 0; a < 3; ++a) {
    const int64_t c = b.center[size_t(a)] - shift[a], r = int64_t(std::min(b.radiusMm / g.spacing[a], double(g.dims[a])));
    lo[a] = std::max<int64_t>(0, c - r);
    hi[a] = std::min<int64_t>(g.dims[a] - 1, c + r);
  }
  for (int64_t k = lo[2]; k <= hi[2]; ++k)
    for (int64_t j = lo[1]; j <= hi[1]; ++j)
      for (int64_t i = lo[0]; i <= hi[0]; ++i) {
        const double d[3] = {double(i + shift[0] - b.center[0]) * g.spacing[0], double(j + shift[1] - b.center[1]) * g.spacing[1],
                             double(k + shift[2] - b.center[2]) * g.spacing[2]};
        if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= b.radiusMm * b.radiusMm && f.probability(f.at(i, j, k)) > 0) return true;
      }
  return false;
}

}  // namespace

std::vector<size_t> bubblesOffBone(const SpeedField& f, const std::vector<Bubble>& bubbles, const Index3& shift) {
  std::vector<size_t> off;
  for (size_t b = 0; b < bubbles.size(); ++b)
    if (!onBone(f, bubbles[b], shift)) off.push_back(b);
  return off;
}

}  // namespace osteo::segmentation
