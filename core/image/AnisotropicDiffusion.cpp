#include "image/AnisotropicDiffusion.h"

#include <cmath>
#include <string>

#include "base/Parallel.h"
#include "image/SliceWise.h"
#include "base/ParamsJson.h"

namespace osteo::image {
namespace {

FloatVolume diffuse(FloatVolume cur, const AnisoParams& p, bool threaded, const TaskContext& ctx) {
  const Index3 d = cur.geom.dims;
  const int64_t sx = 1, sy = d[0], sz = d[0] * d[1];
  const float inv = float(1.0 / p.conductance), lambda = float(p.step);
  FloatVolume next(cur.geom);
  auto flux = [inv](float diff) { const float t = diff * inv; return std::exp(-t * t) * diff; };
  for (int it = 0; it < p.iterations && !ctx.cancelled(); ++it) {
    auto row = [&](int64_t jk) {
      const int64_t j = jk % d[1], k = jk / d[1];
      const float* c = cur.data.data() + sy * j + sz * k;
      float* o = next.data.data() + sy * j + sz * k;
      const int64_t up = j > 0 ? -sy : 0, dn = j + 1 < d[1] ? sy : 0;
      const int64_t fw = k > 0 ? -sz : 0, bk = k + 1 < d[2] ? sz : 0;
      for (int64_t i = 0; i < d[0]; ++i) {
        const float v = c[i];
        float s = 0;
        if (i > 0) s += flux(c[i - sx] - v);
        if (i + 1 < d[0]) s += flux(c[i + sx] - v);
        if (up) s += flux(c[i + up] - v);
        if (dn) s += flux(c[i + dn] - v);
        if (fw) s += flux(c[i + fw] - v);
        if (bk) s += flux(c[i + bk] - v);
        o[i] = v + lambda * s;
      }
    };
    if (threaded)
      parallelFor(0, d[1] * d[2], row);
    else
      for (int64_t jk = 0; jk < d[1] * d[2]; ++jk) row(jk);
    std::swap(cur, next);
  }
  return cur;
}

}  // namespace

Result<FloatVolume> anisotropicDiffusion(FloatVolume in, const AnisoParams& p, TaskContext& ctx) {
  if (auto s = osteo::validate(p); !s) return s.error();
  if (p.plane == Plane::Volume3D && p.step > 1.0 / 6.0 + 1e-12)
    return badInput("aniso: step " + std::to_string(p.step) +
                    " is unstable in 3D (6 neighbours): use a step of at most 1/6 = 0.1667");
  return applyInPlane(std::move(in), p.plane,
                      [&p](FloatVolume b, bool threaded, const TaskContext& c) { return diffuse(std::move(b), p, threaded, c); },
                      ctx, p.iterations);  // each iteration reaches one voxel farther
}

}  // namespace osteo::image
