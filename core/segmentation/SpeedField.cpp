#include "segmentation/SpeedField.h"

#include <cmath>

#include "base/Memory.h"

namespace osteo::segmentation {

SpeedField::SpeedField(image::FloatVolume&& probability, const SnakeParams& p)
    : grid_(probability.geom), curvatureWeight_(float(p.curvature)), blocked_(float(-p.propagation)) {
  code_ = convertReleasing<int16_t>(std::move(probability.data), [](float v) {
    // not finite or out of range: clamped (a NaN is no bone)
    const float c = !(v >= -1.0f) ? -1.0f : v > 1.0f ? 1.0f : v;
    return int16_t(std::lround(c * float(kScale)));
  });
  auto table = [](double weight, double exponent, bool keepSign) {
    std::vector<float> t(2 * kScale + 1);
    for (int c = -kScale; c <= kScale; ++c) {
      const double v = double(c) / kScale, m = exponent == 1 ? std::abs(v) : std::pow(std::abs(v), exponent);
      t[size_t(c + kScale)] = float(weight * (keepSign ? std::copysign(m, v) : m));
    }
    return t;
  };
  prop_ = table(p.propagation, p.propagationExponent, true);
  if (p.curvatureExponent != 0) curv_ = table(p.curvature, p.curvatureExponent, false);
  if (p.advection != 0) adv_ = table(p.advection, p.advectionExponent, true);
}

}  // namespace osteo::segmentation
