#include "surface/Smoothing.h"

#include <vtkPolyData.h>
#include <vtkSmoothPolyDataFilter.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include <algorithm>
#include <cmath>

#include "base/Parallel.h"
#include "base/VecMath.h"
#include "base/ParamsJson.h"
#include "surface/MeshTopology.h"
#include "surface/SurfaceVtk.h"
#include "surface/Untangle.h"
#include "surface/VtkTask.h"

namespace osteo::surface {
namespace {

// Each node's neighbours, compressed: nbr[first[i] .. first[i + 1]).
struct Neighbours {
  std::vector<int32_t> first, nbr;
  explicit Neighbours(const Surface& s) {
    first.push_back(0);
    for (const auto& l : nodeNeighbours(s)) {
      nbr.insert(nbr.end(), l.begin(), l.end());
      first.push_back(int32_t(nbr.size()));
    }
  }
};

// One umbrella step x <- x + f (mean of the neighbours - x), then back into the ball of radius
// bound around the start position.
void step(const Neighbours& n, const std::vector<Vec3>& start, const std::vector<Vec3>& x, std::vector<Vec3>& y,
          double f, double bound) {
  parallelFor(0, int64_t(x.size()), [&](int64_t i) {
    const int32_t b = n.first[i], e = n.first[i + 1];
    if (b == e) {
      y[i] = x[i];
      return;
    }
    Vec3 m{0, 0, 0};
    for (int32_t k = b; k < e; ++k)
      for (int a = 0; a < 3; ++a) m[a] += x[n.nbr[k]][a];
    Vec3 d;
    for (int a = 0; a < 3; ++a) d[a] = x[i][a] + f * (m[a] / double(e - b) - x[i][a]) - start[i][a];
    const double len = norm(d);
    const double scale = len > bound ? bound / len : 1.0;
    for (int a = 0; a < 3; ++a) y[i][a] = start[i][a] + scale * d[a];
  });
}

Result<Surface> boundedSmooth(const Surface& in, const SmoothParams& p, const TaskContext& ctx, double bound,
                              double targetVolume) {
  const Neighbours n(in);
  std::vector<Vec3> x = in.points, y(x.size());
  // Taubin: a shrinking step lambda and an inflating step mu with 1/lambda + 1/mu = pass band.
  const double lambda = 0.5, kpb = std::min(p.passBand, 1.9), mu = 1.0 / (kpb - 1.0 / lambda);
  for (int it = 0; it < p.iterations; ++it) {
    if (it % 16 == 0) {
      if (ctx.cancelled()) return cancelledError();
      ctx.progress(double(it) / p.iterations, "smoothing");
    }
    if (p.method == SmoothMethod::Laplacian) {
      step(n, in.points, x, y, p.relaxation, bound);
    } else {
      step(n, in.points, x, y, lambda, bound);
      x.swap(y);
      step(n, in.points, x, y, mu, bound);
    }
    x.swap(y);
  }
  Surface out{std::move(x), in.triangles};
  restoreVolume(out, targetVolume > 0 ? targetVolume : signedVolume(in), bound);
  untangle(out, in);
  return out;
}

}  // namespace

void restoreVolume(Surface& s, double target, double bound) {
  double total = 0;
  for (int it = 0; it < 4; ++it) {
    const double a = area(s);
    if (a <= 0) return;
    double delta = (target - signedVolume(s)) / a;
    delta = std::clamp(total + delta, -bound, bound) - total;
    if (std::abs(delta) < 1e-6 * bound) return;
    const auto n = nodeNormals(s);
    for (size_t v = 0; v < s.points.size(); ++v)
      for (int k = 0; k < 3; ++k) s.points[v][k] += delta * n[v][k];
    total += delta;
  }
}

Result<Surface> smooth(const Surface& in, const SmoothParams& p, const TaskContext& ctx, double voxelMm,
                       double targetVolumeMm3) {
  if (auto s = osteo::validate(p); !s) return s.error();
  if (in.empty()) return badInput("smooth: the surface is empty");
  if (p.iterations == 0) return in;
  if (p.maxDisplacement > 0) return boundedSmooth(in, p, ctx, p.maxDisplacement * voxelMm, targetVolumeMm3);
  auto pd = toPolyData(in);
  Surface out;
  if (p.method == SmoothMethod::Laplacian) {
    auto f = vtkSmartPointer<vtkSmoothPolyDataFilter>::New();
    f->SetInputData(pd);
    f->SetNumberOfIterations(p.iterations);
    f->SetRelaxationFactor(p.relaxation);
    f->SetConvergence(p.convergence);
    f->FeatureEdgeSmoothingOff();
    f->BoundarySmoothingOn();
    if (auto s = runVtk(f, ctx, "Laplacian smoothing"); !s) return s.error();
    out = fromPolyData(f->GetOutput());
  } else {
    auto f = vtkSmartPointer<vtkWindowedSincPolyDataFilter>::New();
    f->SetInputData(pd);
    f->SetNumberOfIterations(p.iterations);
    f->SetPassBand(p.passBand);
    f->NormalizeCoordinatesOn();  // numerically stable for any scale
    f->FeatureEdgeSmoothingOff();
    f->BoundarySmoothingOn();
    f->NonManifoldSmoothingOn();
    if (auto s = runVtk(f, ctx, "windowed-sinc smoothing"); !s) return s.error();
    out = fromPolyData(f->GetOutput());
  }
  return out;
}

}  // namespace osteo::surface
