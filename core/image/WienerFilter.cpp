#include "image/WienerFilter.h"

#include <algorithm>
#include <utility>

#include "image/GaussianFilter.h"
#include "image/SliceWise.h"
#include "base/ParamsJson.h"

namespace osteo::image {
namespace {

// The window's mean and variance at every voxel (borders replicate), in three blocks besides the
// input: the mean, the mean of squares that becomes the variance, and one scratch the box passes
// alternate with.
std::pair<FloatVolume, FloatVolume> localMoments(const FloatVolume& in, int size, bool threaded) {
  const std::vector<double> box(size, 1.0 / size);
  FloatVolume mean = in, var = in, scratch(in.geom);
  for (float& x : var.data) x = x * x;
  for (int a = 0; a < 3; ++a)
    if (in.geom.dims[a] > 1)
      for (FloatVolume* v : {&mean, &var}) {
        convolveAxisInto(v->data.data(), scratch.data.data(), in.geom.dims, a, box, threaded);
        std::swap(v->data, scratch.data);
      }
  for (size_t i = 0; i < var.data.size(); ++i) var.data[i] = std::max(0.0f, var.data[i] - mean.data[i] * mean.data[i]);
  return {std::move(mean), std::move(var)};
}

double sumOf(const FloatVolume& v, size_t from, size_t to) {
  double total = 0;
  for (size_t i = from; i < to; ++i) total += v.data[i];
  return total;
}

// Filters `in` in place with noise n, or with the mean local variance of `in` when n < 0.
FloatVolume wiener(FloatVolume in, int size, double n, bool threaded) {
  const auto [mean, var] = localMoments(in, size, threaded);
  if (n < 0) n = sumOf(var, 0, var.data.size()) / double(var.data.size());
  for (size_t i = 0; i < in.data.size(); ++i) {
    const double v = var.data[i], m = mean.data[i], den = std::max(v, n);
    in.data[i] = float(den > 0 ? m + std::max(0.0, v - n) / den * (in.data[i] - m) : m);
  }
  return in;
}

// The mean local variance of the whole volume (the noise wiener2 assumes), slab by slab: each slab's
// variances are those of the whole volume, its window's reach of slices more either side given.
double meanLocalVariance(const FloatVolume& in, int size, const TaskContext& ctx) {
  const size_t plane = size_t(in.geom.dims[0] * in.geom.dims[1]);
  double total = 0;
  int64_t done = 0;
  forEachSlab(in, size / 2, [&](const FloatVolume& block, int64_t first, int64_t count) {
    const FloatVolume var = localMoments(block, size, true).second;
    total += sumOf(var, size_t(first) * plane, size_t(first + count) * plane);
    done += count;
    ctx.progress(double(done) / double(in.geom.dims[2]), "the noise: the mean local variance");
    return !ctx.cancelled();
  });
  return total / double(in.data.size());
}

}  // namespace

Result<FloatVolume> wienerFilter(FloatVolume in, const WienerParams& p, TaskContext& ctx) {
  if (auto s = osteo::validate(p); !s) return s.error();
  if (p.size % 2 == 0) return badInput("wiener: size must be odd, got " + std::to_string(p.size));
  if (in.data.empty()) return in;
  // Slice-wise, each slice's own noise; in 3D the whole volume's, found first, so that the filter
  // then runs slab by slab.
  const double noise = p.noise < 0 && p.plane == Plane::Volume3D ? meanLocalVariance(in, p.size, ctx) : p.noise;
  if (ctx.cancelled()) return cancelledError();
  return applyInPlane(std::move(in), p.plane,
                      [&p, noise](FloatVolume b, bool threaded, const TaskContext&) {
                        return wiener(std::move(b), p.size, noise, threaded);
                      },
                      ctx, p.size / 2);
}

}  // namespace osteo::image
