#include "image/JointGaps.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "base/Parallel.h"
#include "base/ParamsJson.h"
#include "image/GaussianFilter.h"
#include "image/Neighbourhood.h"
#include "image/SliceWise.h"

namespace osteo::image {
namespace {

// Sampled Gaussian and its first two derivatives (voxel units), the Gaussian normalised to sum 1.
std::array<std::vector<double>, 3> gaussianDerivatives(double sigma) {
  const int r = std::max(1, int(4 * sigma + 0.5));
  std::array<std::vector<double>, 3> k;
  for (auto& v : k) v.resize(size_t(2 * r + 1));
  double sum = 0;
  for (int t = -r; t <= r; ++t) sum += k[0][size_t(t + r)] = std::exp(-0.5 * t * t / (sigma * sigma));
  for (int t = -r; t <= r; ++t) {
    const double g = k[0][size_t(t + r)] /= sum, s2 = sigma * sigma;
    k[1][size_t(t + r)] = -t / s2 * g;
    k[2][size_t(t + r)] = (t * t - s2) / (s2 * s2) * g;
  }
  return k;
}

// Eigenvalues of a symmetric 3x3 matrix (h: xx, yy, zz, xy, xz, yz) in ascending order, and the
// unit eigenvector of the largest; false where that one is not distinct (no single direction).
bool largestEigen(const double h[6], double lambda[3], double dir[3]) {
  const double a00 = h[0], a11 = h[1], a22 = h[2], a01 = h[3], a02 = h[4], a12 = h[5];
  const double q = (a00 + a11 + a22) / 3;
  const double p1 = a01 * a01 + a02 * a02 + a12 * a12;
  const double p2 = (a00 - q) * (a00 - q) + (a11 - q) * (a11 - q) + (a22 - q) * (a22 - q) + 2 * p1;
  const double p = std::sqrt(p2 / 6);
  if (p < 1e-12) return false;  // a multiple of the identity
  const double b00 = (a00 - q) / p, b11 = (a11 - q) / p, b22 = (a22 - q) / p, b01 = a01 / p, b02 = a02 / p,
               b12 = a12 / p;
  const double det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02);
  const double phi = std::acos(std::clamp(det / 2, -1.0, 1.0)) / 3;
  lambda[2] = q + 2 * p * std::cos(phi);
  lambda[0] = q + 2 * p * std::cos(phi + 2 * std::numbers::pi / 3);
  lambda[1] = 3 * q - lambda[0] - lambda[2];
  // The eigenvector is orthogonal to the rows of A - lambda I: the longest cross product of two rows.
  const double r[3][3] = {{a00 - lambda[2], a01, a02}, {a01, a11 - lambda[2], a12}, {a02, a12, a22 - lambda[2]}};
  double best = 0;
  for (int u = 0; u < 3; ++u) {
    const double* x = r[u];
    const double* y = r[(u + 1) % 3];
    const double c[3] = {x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
    const double n = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    if (n > best) {
      best = n;
      for (int a = 0; a < 3; ++a) dir[a] = c[a];
    }
  }
  if (best < 1e-24) return false;
  const double n = std::sqrt(best);
  for (int a = 0; a < 3; ++a) dir[a] /= n;
  return true;
}

float trilinear(const FloatVolume& v, const double x[3]) {
  const Index3 d = v.geom.dims;
  int64_t i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double c = std::clamp(x[a], 0.0, double(d[a] - 1));
    i0[a] = std::min<int64_t>(int64_t(c), d[a] - 1);
    f[a] = c - double(i0[a]);
  }
  double s = 0;
  for (int corner = 0; corner < 8; ++corner) {
    double w = 1;
    int64_t ix[3];
    for (int a = 0; a < 3; ++a) {
      const bool up = (corner >> a) & 1;
      ix[a] = clampIndex(i0[a] + (up ? 1 : 0), d[a]);
      w *= up ? f[a] : 1 - f[a];
    }
    if (w > 0) s += w * v.at(ix[0], ix[1], ix[2]);
  }
  return float(s);
}

FloatVolume openInBlock(const FloatVolume& b, const JointGapParams& p, bool threaded, const TaskContext& ctx) {
  const Geometry& g = b.geom;
  std::array<std::array<std::vector<double>, 3>, 3> k;  // per axis, per derivative order
  for (int a = 0; a < 3; ++a) k[size_t(a)] = gaussianDerivatives(p.sigmaMm / g.spacing[a]);
  // One separable pass; along an axis of extent 1 (a slice) smoothing is the identity and a
  // derivative zero.
  auto pass = [&](const FloatVolume& v, int axis, int order) {
    if (g.dims[axis] > 1) return convolveAxis(v, axis, k[size_t(axis)][size_t(order)], threaded);
    return order == 0 ? v : FloatVolume(g);
  };
  // The six second derivatives, sharing the passes along k and j.
  FloatVolume hxx, hyy, hzz, hxy, hxz, hyz;
  {
    const FloatVolume z2 = pass(b, 2, 2);
    hzz = pass(pass(z2, 1, 0), 0, 0);
  }
  if (ctx.cancelled()) return b;
  {
    const FloatVolume z1 = pass(b, 2, 1);
    hyz = pass(pass(z1, 1, 1), 0, 0);
    hxz = pass(pass(z1, 1, 0), 0, 1);
  }
  if (ctx.cancelled()) return b;
  {
    const FloatVolume z0 = pass(b, 2, 0);
    hyy = pass(pass(z0, 1, 2), 0, 0);
    hxy = pass(pass(z0, 1, 1), 0, 1);
    hxx = pass(pass(z0, 1, 0), 0, 2);
  }
  if (ctx.cancelled()) return b;
  // Scale-normalised, in mm: sigma^2 d2I / (dx_a dx_b), so that depth is in HU at any spacing.
  const double s2 = p.sigmaMm * p.sigmaMm;
  const Vec3 sp = g.spacing;
  FloatVolume out = b;
  auto plane = [&](int64_t kk) {
    for (int64_t j = 0; j < g.dims[1]; ++j)
      for (int64_t i = 0; i < g.dims[0]; ++i) {
        const int64_t o = g.offset(i, j, kk);
        const double h[6] = {s2 * hxx.data[size_t(o)] / (sp[0] * sp[0]), s2 * hyy.data[size_t(o)] / (sp[1] * sp[1]),
                             s2 * hzz.data[size_t(o)] / (sp[2] * sp[2]), s2 * hxy.data[size_t(o)] / (sp[0] * sp[1]),
                             s2 * hxz.data[size_t(o)] / (sp[0] * sp[2]), s2 * hyz.data[size_t(o)] / (sp[1] * sp[2])};
        // lambda3 - |lambda1| - |lambda2| <= the trace: most voxels stop here.
        if (h[0] + h[1] + h[2] < p.depthHu) continue;
        double lambda[3], dir[3];
        if (!largestEigen(h, lambda, dir)) continue;
        if (lambda[2] - std::abs(lambda[0]) - std::abs(lambda[1]) < p.depthHu) continue;
        const float centre = b.data[size_t(o)];
        bool plates = true;
        for (const double side : {1.0, -1.0}) {
          double x[3] = {double(i), double(j), double(kk)};
          for (int a = 0; a < 3; ++a) x[a] += side * p.reachMm * dir[a] / sp[a];
          const float v = trilinear(b, x);
          plates = plates && v >= p.boneHu && v >= centre + p.depthHu;
        }
        if (plates) out.data[size_t(o)] = std::min(centre, kJointSpaceHu);
      }
  };
  if (threaded)
    parallelFor(0, g.dims[2], plane);
  else
    for (int64_t kk = 0; kk < g.dims[2]; ++kk) plane(kk);
  return out;
}

}  // namespace

Result<FloatVolume> openJointGaps(FloatVolume in, const JointGapParams& p, TaskContext& ctx) {
  if (auto s = osteo::validate(p); !s) return s.error();
  // A voxel's result reads the Gaussian's support and the plates a reach away, along k in voxels.
  const double sz = in.geom.spacing[2];
  const int64_t reach = std::max<int64_t>(int64_t(4 * p.sigmaMm / sz + 0.5), int64_t(std::ceil(p.reachMm / sz)) + 1);
  return applyInPlane(std::move(in), p.plane,
                      [&p](const FloatVolume& b, bool threaded, const TaskContext& c) { return openInBlock(b, p, threaded, c); },
                      ctx, reach);
}

}  // namespace osteo::image
