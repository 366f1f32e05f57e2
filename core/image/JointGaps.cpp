#include "image/JointGaps.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

#include "base/Parallel.h"
#include "base/ParamsJson.h"
#include "image/GaussianFilter.h"
#include "image/Interpolate.h"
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

// Plane-sized scratch of one thread: the passes along k, one along j, the six second derivatives.
struct PlaneScratch {
  std::vector<float> z[3], y, h[6];
  void resize(size_t n) {
    for (auto& v : z) v.resize(n);
    y.resize(n);
    for (auto& v : h) v.resize(n);
  }
};

// One separable pass of derivative `order` within a plane of nx x ny values, along i (axis 0) or
// j (axis 1). Along an axis of extent 1 smoothing is the identity, a derivative zero.
void passInPlane(const std::vector<float>& in, std::vector<float>& out, int64_t nx, int64_t ny, int axis,
                 const std::array<std::vector<double>, 3>& kernels, int order) {
  if ((axis == 0 ? nx : ny) == 1) {
    if (order == 0) out = in;
    else std::fill(out.begin(), out.end(), 0.0f);
    return;
  }
  convolveAxisInto(in.data(), out.data(), {nx, ny, 1}, axis, kernels[size_t(order)], false);
}

// The voxels of plane kk of `v` that are a joint space, appended to `gaps` (offsets in v).
void gapsInPlane(const FloatVolume& v, int64_t kk, const JointGapParams& p,
                 const std::array<std::array<std::vector<double>, 3>, 3>& k, PlaneScratch& s, std::vector<int64_t>& gaps) {
  const Geometry& g = v.geom;
  const int64_t nx = g.dims[0], ny = g.dims[1], nz = g.dims[2], n = nx * ny;
  s.resize(size_t(n));
  // Along k: the Gaussian and its derivatives, or (a slice) the identity and zero.
  for (int order = 0; order < 3; ++order) {
    auto& z = s.z[order];
    std::fill(z.begin(), z.end(), 0.0f);
    if (nz == 1) {
      if (order == 0) std::copy(v.data.begin(), v.data.end(), z.begin());
      continue;
    }
    const auto& w = k[2][size_t(order)];
    const int64_t r = int64_t(w.size()) / 2;
    for (int64_t t = -r; t <= r; ++t) {
      const float wt = float(w[size_t(t + r)]);
      const float* src = v.data.data() + clampIndex(kk + t, nz) * n;
      for (int64_t o = 0; o < n; ++o) z[size_t(o)] += wt * src[o];
    }
  }
  // The six second derivatives: (z order, y order, x order) per component xx, yy, zz, xy, xz, yz.
  static constexpr int kOrders[6][3] = {{0, 0, 2}, {0, 2, 0}, {2, 0, 0}, {0, 1, 1}, {1, 0, 1}, {1, 1, 0}};
  for (int c = 0; c < 6; ++c) {
    passInPlane(s.z[kOrders[c][0]], s.y, nx, ny, 1, k[1], kOrders[c][1]);
    passInPlane(s.y, s.h[c], nx, ny, 0, k[0], kOrders[c][2]);
  }
  // Scale-normalised, in mm: sigma^2 d2I / (dx_a dx_b), so that depth is in HU at any spacing.
  const double s2 = p.sigmaMm * p.sigmaMm;
  const Vec3 sp = g.spacing;
  const double scale[6] = {s2 / (sp[0] * sp[0]), s2 / (sp[1] * sp[1]), s2 / (sp[2] * sp[2]),
                           s2 / (sp[0] * sp[1]), s2 / (sp[0] * sp[2]), s2 / (sp[1] * sp[2])};
  for (int64_t j = 0; j < ny; ++j)
    for (int64_t i = 0; i < nx; ++i) {
      const size_t q = size_t(i + nx * j);
      double h[6];
      for (int c = 0; c < 6; ++c) h[c] = scale[c] * s.h[c][q];
      // lambda3 - |lambda1| - |lambda2| <= the trace: most voxels stop here.
      if (h[0] + h[1] + h[2] < p.depthHu) continue;
      double lambda[3], dir[3];
      if (!largestEigen(h, lambda, dir)) continue;
      if (lambda[2] - std::abs(lambda[0]) - std::abs(lambda[1]) < p.depthHu) continue;
      const int64_t o = g.offset(i, j, kk);
      const float centre = v.data[size_t(o)];
      bool plates = true;
      for (const double side : {1.0, -1.0}) {
        Vec3 x{double(i), double(j), double(kk)};
        for (int a = 0; a < 3; ++a) x[a] += side * p.reachMm * dir[a] / sp[a];
        const float hu = float(trilinearAt(v, x));
        plates = plates && hu >= p.boneHu && hu >= centre + p.depthHu;
      }
      if (plates) gaps.push_back(o);
    }
}

// Plane by plane, each thread with plane-sized scratch only; the gaps are set once all are found
// (each plane reads its neighbours as they were).
void openInPlace(FloatVolume& v, const JointGapParams& p, bool threaded, const TaskContext& ctx) {
  std::array<std::array<std::vector<double>, 3>, 3> k;  // per axis, per derivative order
  for (int a = 0; a < 3; ++a) k[size_t(a)] = gaussianDerivatives(p.sigmaMm / v.geom.spacing[a]);
  const int64_t nz = v.geom.dims[2];
  std::vector<std::vector<int64_t>> gaps(static_cast<size_t>(nz));
  std::atomic<int64_t> done{0};
  auto plane = [&](int64_t kk) {
    if (ctx.cancelled()) return;
    thread_local PlaneScratch scratch;
    gapsInPlane(v, kk, p, k, scratch, gaps[size_t(kk)]);
    if (threaded) ctx.progress(double(++done) / double(nz));
  };
  if (threaded)
    parallelFor(0, nz, plane);
  else
    for (int64_t kk = 0; kk < nz; ++kk) plane(kk);
  for (const auto& in : gaps)
    for (int64_t o : in) v.data[size_t(o)] = std::min(v.data[size_t(o)], kJointSpaceHu);
}

}  // namespace

Result<FloatVolume> openJointGaps(FloatVolume in, const JointGapParams& p, TaskContext& ctx) {
  if (auto s = osteo::validate(p); !s) return s.error();
  if (normalAxis(p.plane) < 0) {
    openInPlace(in, p, true, ctx);
    if (ctx.cancelled()) return cancelledError();
    return in;
  }
  return applyInPlane(std::move(in), p.plane,
                      [&p](FloatVolume b, bool threaded, const TaskContext& c) {
                        openInPlace(b, p, threaded, c);
                        return b;
                      },
                      ctx);
}

}  // namespace osteo::image
