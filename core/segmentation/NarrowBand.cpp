#include "segmentation/NarrowBand.h"

#include <algorithm>
#include <cmath>

#include "base/Parallel.h"

namespace osteo::segmentation {
namespace {

constexpr int kLayers = 3;          // band half-width, in layers of h
constexpr int kRebuildEvery = 4;    // the front moves at most h/6 per iteration: 4 keep it well inside
constexpr int64_t kChunk = 4096;    // fixed chunks: sums come out the same whatever the thread count

}  // namespace

NarrowBand::NarrowBand(image::FloatVolume& phi, std::vector<float> propagation, std::vector<float> curvature,
                       float curvatureWeight)
    : phi_(phi), prop_(std::move(propagation)), curv_(std::move(curvature)), curvWeight_(curvatureWeight) {
  h_ = std::min({phi.geom.spacing[0], phi.geom.spacing[1], phi.geom.spacing[2]});
  layer_.assign(phi.data.size(), 0);
  rebuild();
}

void NarrowBand::restart() {
  for (int64_t o : band_) layer_[size_t(o)] = 0;
  band_.clear();
  rebuild();
}

void NarrowBand::rebuild() {
  const Index3 d = phi_.geom.dims;
  const int64_t st[3] = {1, d[0], d[0] * d[1]};
  float* phi = phi_.data.data();
  // Voxels that may carry the band: all but the grid's outermost (their neighbours must exist).
  auto interior = [&](int64_t o) {
    const int64_t i = o % d[0], j = (o / d[0]) % d[1], k = o / st[2];
    return i > 0 && j > 0 && k > 0 && i + 1 < d[0] && j + 1 < d[1] && k + 1 < d[2];
  };
  // The zero crossing: voxels with a face neighbour on the other side. The first time, every voxel
  // is looked at (slice by slice); later only the band (the contour never leaves it between rebuilds).
  auto crossing = [&](int64_t o) {
    const bool in = phi[o] <= 0;
    for (int a = 0; a < 3; ++a)
      if ((phi[o - st[a]] <= 0) != in || (phi[o + st[a]] <= 0) != in) return true;
    return false;
  };
  std::vector<std::vector<int64_t>> found;
  if (band_.empty()) {
    found.resize(size_t(d[2]));
    parallelFor(1, d[2] - 1, [&](int64_t k) {
      for (int64_t j = 1; j + 1 < d[1]; ++j)
        for (int64_t i = 1; i + 1 < d[0]; ++i) {
          const int64_t o = i + st[1] * j + st[2] * k;
          if (crossing(o)) found[size_t(k)].push_back(o);
        }
    });
  } else {
    const int64_t nb = int64_t(band_.size()), chunks = (nb + kChunk - 1) / kChunk;
    found.resize(size_t(chunks));
    parallelFor(0, chunks, [&](int64_t c) {
      for (int64_t b = c * kChunk; b < std::min(nb, (c + 1) * kChunk); ++b)
        if (interior(band_[size_t(b)]) && crossing(band_[size_t(b)])) found[size_t(c)].push_back(band_[size_t(b)]);
    });
  }
  std::vector<int64_t> zero;
  for (auto& f : found) zero.insert(zero.end(), f.begin(), f.end());
  std::vector<float> zeroValue(zero.size());  // the crossing voxels' distance, phi / |grad phi|
  const double inv[3] = {1 / phi_.geom.spacing[0], 1 / phi_.geom.spacing[1], 1 / phi_.geom.spacing[2]};
  parallelFor(0, int64_t(zero.size()), [&](int64_t n) {
    const int64_t o = zero[size_t(n)];
    double g2 = 1e-12;
    for (int a = 0; a < 3; ++a) {
      const double g = 0.5 * (phi[o + st[a]] - phi[o - st[a]]) * inv[a];
      g2 += g * g;
    }
    zeroValue[size_t(n)] = float(std::clamp(phi[o] / std::sqrt(g2), -h_ / 2, h_ / 2));
  });
  // Old band voxels not in the new one keep only their side, as far as the band's edge.
  const float far = float((kLayers + 1) * h_);
  for (int64_t o : band_) {
    phi[o] = phi[o] <= 0 ? -far : far;
    layer_[size_t(o)] = 0;
  }
  band_ = zero;
  for (size_t n = 0; n < zero.size(); ++n) {
    phi[zero[size_t(n)]] = zeroValue[n];
    layer_[size_t(zero[n])] = 1;
  }
  // Layers 1..kLayers: the face neighbours of the last layer, each valued from its neighbours in it
  // (a pull, so the order voxels are found in does not matter), sorted to keep the band's order fixed.
  std::vector<int64_t> last = zero;
  for (int l = 1; l <= kLayers; ++l) {
    std::vector<int64_t> next;
    for (int64_t o : last)
      for (int a = 0; a < 3; ++a)
        for (int64_t q : {o - st[a], o + st[a]})
          if (layer_[size_t(q)] == 0 && interior(q)) {
            layer_[size_t(q)] = int8_t(l + 1);
            next.push_back(q);
          }
    std::sort(next.begin(), next.end());
    std::vector<float> value(next.size());
    parallelFor(0, int64_t(next.size()), [&](int64_t n) {
      const int64_t q = next[size_t(n)];
      float nearest = far;
      for (int a = 0; a < 3; ++a)
        for (int64_t p : {q - st[a], q + st[a]})
          if (layer_[size_t(p)] == l) nearest = std::min(nearest, std::abs(phi[p]));
      value[size_t(n)] = phi[q] <= 0 ? -(nearest + float(h_)) : nearest + float(h_);
    });
    for (size_t n = 0; n < next.size(); ++n) phi[next[n]] = value[n];
    band_.insert(band_.end(), next.begin(), next.end());
    last = std::move(next);
  }
  std::sort(band_.begin(), band_.end());
  update_.assign(band_.size(), 0.0f);
  sinceRebuild_ = 0;
}

NarrowBand::Step NarrowBand::iterate() {
  const Index3 d = phi_.geom.dims;
  const int64_t st[3] = {1, d[0], d[0] * d[1]};
  const double sc[3] = {1 / phi_.geom.spacing[0], 1 / phi_.geom.spacing[1], 1 / phi_.geom.spacing[2]};
  float* phi = phi_.data.data();
  const int64_t n = int64_t(band_.size()), chunks = (n + kChunk - 1) / kChunk;
  std::vector<double> maxProp(size_t(chunks), 0.0), maxCurv(size_t(chunks), 0.0);
  // The updates of every band voxel from the level set as it is (ITK's LevelSetFunction::ComputeUpdate).
  parallelFor(0, chunks, [&](int64_t c) {
    for (int64_t b = c * kChunk; b < std::min(n, (c + 1) * kChunk); ++b) {
      const int64_t o = band_[size_t(b)];
      const double v = phi[o];
      double dx[3], dxx[3][3], fwd[3], bwd[3], g2 = 1e-6;
      for (int a = 0; a < 3; ++a) {
        const double up = phi[o + st[a]], down = phi[o - st[a]];
        dx[a] = 0.5 * (up - down) * sc[a];
        dxx[a][a] = (up + down - 2 * v) * sc[a] * sc[a];
        fwd[a] = (up - v) * sc[a];
        bwd[a] = (v - down) * sc[a];
        g2 += dx[a] * dx[a];
      }
      for (int a = 0; a < 3; ++a)
        for (int e = a + 1; e < 3; ++e)
          dxx[a][e] = dxx[e][a] = 0.25 * (phi[o - st[a] - st[e]] - phi[o - st[a] + st[e]] - phi[o + st[a] - st[e]] +
                                          phi[o + st[a] + st[e]]) * sc[a] * sc[e];
      double curvature = 0;
      const float weight = curv_.empty() ? curvWeight_ : curv_[size_t(o)];
      if (weight != 0) {
        double k = 0;
        for (int a = 0; a < 3; ++a)
          for (int e = 0; e < 3; ++e)
            if (e != a) k += dxx[e][e] * dx[a] * dx[a] - dx[a] * dx[e] * dxx[a][e];
        curvature = k / g2 * weight;
      }
      const double f = prop_[size_t(o)];
      double grad = 0;
      for (int a = 0; a < 3; ++a) {
        const double lo = f > 0 ? std::max(bwd[a], 0.0) : std::min(bwd[a], 0.0);
        const double hi = f > 0 ? std::min(fwd[a], 0.0) : std::max(fwd[a], 0.0);
        grad += lo * lo + hi * hi;
      }
      update_[size_t(b)] = float(curvature - f * std::sqrt(grad));
      if (std::abs(v) < h_) {  // the time step is the contour's, as ITK's is its active layer's
        maxProp[size_t(c)] = std::max(maxProp[size_t(c)], std::abs(f));
        maxCurv[size_t(c)] = std::max(maxCurv[size_t(c)], std::abs(curvature));
      }
    }
  });
  const double mp = *std::max_element(maxProp.begin(), maxProp.end()), mc = *std::max_element(maxCurv.begin(), maxCurv.end());
  // ITK's CFL step: 1 / (2 * dimension) over the largest propagation (or curvature) change, per mm.
  constexpr double kWave = 1.0 / 6.0;
  double dt = mc > 0 ? (mp > 0 ? std::min(kWave / mp, kWave / mc) : kWave / mc) : (mp > 0 ? kWave / mp : 0.0);
  dt *= h_;
  std::vector<int64_t> moved(size_t(chunks), 0), near(size_t(chunks), 0);
  std::vector<double> sq(size_t(chunks), 0.0);
  parallelFor(0, chunks, [&](int64_t c) {
    for (int64_t b = c * kChunk; b < std::min(n, (c + 1) * kChunk); ++b) {
      float& v = phi[band_[size_t(b)]];
      const float change = float(dt) * update_[size_t(b)];
      if (std::abs(v) < h_) {
        sq[size_t(c)] += double(change) * change;
        ++near[size_t(c)];
      }
      const bool wasIn = v <= 0;
      v += change;
      moved[size_t(c)] += (v <= 0) != wasIn;
    }
  });
  Step s;
  int64_t total = 0;
  double sum = 0;
  for (int64_t c = 0; c < chunks; ++c) {
    s.moved += moved[size_t(c)];
    total += near[size_t(c)];
    sum += sq[size_t(c)];
  }
  s.rmsChange = total ? std::sqrt(sum / double(total)) : 0.0;
  if (++sinceRebuild_ >= kRebuildEvery) rebuild();
  return s;
}

}  // namespace osteo::segmentation
