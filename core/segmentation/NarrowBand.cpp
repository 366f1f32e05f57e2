#include "segmentation/NarrowBand.h"

#include <algorithm>
#include <cmath>

#include "base/Parallel.h"

namespace osteo::segmentation {
namespace {

constexpr int kLayers = 2;  // layers of h either side of the crossing: the PDE's stencil reaches two
constexpr int64_t kChunk = 4096;    // fixed chunks: sums come out the same whatever the thread count

}  // namespace

NarrowBand::NarrowBand(image::FloatVolume& phi, std::vector<float> propagation, std::vector<float> curvature,
                       float curvatureWeight, std::vector<float> advection)
    : phi_(phi), prop_(std::move(propagation)), curv_(std::move(curvature)), adv_(std::move(advection)),
      curvWeight_(curvatureWeight) {
  h_ = std::min({phi.geom.spacing[0], phi.geom.spacing[1], phi.geom.spacing[2]});
  layer_.assign(phi.data.size(), 0);
  rebuild();
}

void NarrowBand::restart() {
  flips_.clear();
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
  // The crossing keeps its values: only the PDE moves the contour (re-distancing it, as from
  // phi / |grad phi|, shifts it a little each time, which adds up where the speed is weak; as in ITK's
  // sparse field, whose active layer is never re-distanced). Old band voxels not in the new band
  // keep only their side, as far as the band's edge.
  const float far = float((kLayers + 1) * h_);
  for (int64_t o : zero) layer_[size_t(o)] = -1;
  for (int64_t o : band_)
    if (layer_[size_t(o)] != -1) {
      phi[o] = phi[o] <= 0 ? -far : far;
      layer_[size_t(o)] = 0;
    }
  band_ = zero;
  for (int64_t o : zero) layer_[size_t(o)] = 1;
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
    // The crossing (found in band or slice order) and each layer are sorted: merging them keeps
    // the band sorted in linear time.
    std::vector<int64_t> merged(band_.size() + next.size());
    std::merge(band_.begin(), band_.end(), next.begin(), next.end(), merged.begin());
    band_ = std::move(merged);
    last = std::move(next);
  }
  front_ = std::move(zero);
  update_.assign(front_.size(), 0.0f);
}

// The propagation at the contour point nearest voxel o, linearly interpolated (ITK's sparse field
// with its default InterpolateSurfaceLocation): a voxel just outside a thin bright wall moves with
// the wall's speed, not its own, so fronts run along thin cortex as ITK's do. The nearest point is
// o - phi grad phi / |grad phi|^2, the gradient taken towards the contour where it lies between
// two neighbours (ITK's choice).
float NarrowBand::speedAtSurface(int64_t o, float v) const {
  const Index3 d = phi_.geom.dims;
  const int64_t st[3] = {1, d[0], d[0] * d[1]};
  const float* phi = phi_.data.data();
  if (v == 0) return prop_[size_t(o)];
  double g[3], g2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double up = phi[o + st[a]], down = phi[o - st[a]];
    if (up * down >= 0) g[a] = std::abs(up - v) > std::abs(v - down) ? up - v : v - down;
    else g[a] = up * v < 0 ? up - v : v - down;
    g2 += g[a] * g[a];
  }
  const int64_t idx[3] = {o % d[0], (o / d[0]) % d[1], o / st[2]};
  int64_t base[3];
  double w[3];
  for (int a = 0; a < 3; ++a) {
    const double c = double(idx[a]) - g[a] * v / (g2 + 1e-9);
    if (c < 0 || c > double(d[a] - 1)) return prop_[size_t(o)];  // off the grid: the voxel's own, as ITK
    base[a] = std::min<int64_t>(int64_t(c), d[a] - 2);
    w[a] = c - double(base[a]);
  }
  const float* p = prop_.data() + base[0] + st[1] * base[1] + st[2] * base[2];
  double f = 0;
  for (int corner = 0; corner < 8; ++corner) {
    double weight = 1;
    int64_t at = 0;
    for (int a = 0; a < 3; ++a) {
      const bool high = corner >> a & 1;
      weight *= high ? w[a] : 1 - w[a];
      at += high ? st[a] : 0;
    }
    if (weight > 0) f += weight * p[at];
  }
  return float(f);
}

NarrowBand::Step NarrowBand::iterate() {
  const Index3 d = phi_.geom.dims;
  const int64_t st[3] = {1, d[0], d[0] * d[1]};
  const double sc[3] = {1 / phi_.geom.spacing[0], 1 / phi_.geom.spacing[1], 1 / phi_.geom.spacing[2]};
  float* phi = phi_.data.data();
  const int64_t n = int64_t(front_.size()), chunks = (n + kChunk - 1) / kChunk;
  std::vector<double> maxProp(size_t(chunks), 0.0), maxCurv(size_t(chunks), 0.0), maxAdv(size_t(chunks), 0.0);
  // The updates of the crossing voxels from the level set as it is (ITK's LevelSetFunction::ComputeUpdate).
  parallelFor(0, chunks, [&](int64_t c) {
    for (int64_t b = c * kChunk; b < std::min(n, (c + 1) * kChunk); ++b) {
      const int64_t o = front_[size_t(b)];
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
      const double f = speedAtSurface(o, v);
      double grad = 0;
      for (int a = 0; a < 3; ++a) {
        const double lo = f > 0 ? std::max(bwd[a], 0.0) : std::min(bwd[a], 0.0);
        const double hi = f > 0 ? std::min(fwd[a], 0.0) : std::max(fwd[a], 0.0);
        grad += lo * lo + hi * hi;
      }
      // Advection along the potential's gradient (central differences), upwind as ITK's.
      double advection = 0;
      if (!adv_.empty())
        for (int a = 0; a < 3; ++a) {
          const double field = 0.5 * (adv_[size_t(o + st[a])] - adv_[size_t(o - st[a])]) * sc[a];
          advection += field * (field > 0 ? bwd[a] : fwd[a]);
          maxAdv[size_t(c)] = std::max(maxAdv[size_t(c)], std::abs(field));
        }
      update_[size_t(b)] = float(curvature - f * std::sqrt(grad) - advection);
      maxProp[size_t(c)] = std::max(maxProp[size_t(c)], std::abs(f));
      maxCurv[size_t(c)] = std::max(maxCurv[size_t(c)], std::abs(curvature));
    }
  });
  // ITK's CFL step: 1 / (2 * dimension) over the largest propagation plus advection (or curvature)
  // change, per mm.
  const double mp = *std::max_element(maxProp.begin(), maxProp.end()) + *std::max_element(maxAdv.begin(), maxAdv.end()),
               mc = *std::max_element(maxCurv.begin(), maxCurv.end());
  constexpr double kWave = 1.0 / 6.0;
  double dt = mc > 0 ? (mp > 0 ? std::min(kWave / mp, kWave / mc) : kWave / mc) : (mp > 0 ? kWave / mp : 0.0);
  dt *= h_;
  std::vector<int64_t> moved(size_t(chunks), 0);
  std::vector<double> sq(size_t(chunks), 0.0);
  std::vector<std::vector<int64_t>> flipped(recording_ ? size_t(chunks) : 0);
  parallelFor(0, chunks, [&](int64_t c) {
    for (int64_t b = c * kChunk; b < std::min(n, (c + 1) * kChunk); ++b) {
      float& v = phi[front_[size_t(b)]];
      const float change = float(dt) * update_[size_t(b)];
      sq[size_t(c)] += double(change) * change;
      const bool wasIn = v <= 0;
      v += change;
      if ((v <= 0) != wasIn) {
        ++moved[size_t(c)];
        if (recording_) flipped[size_t(c)].push_back(front_[size_t(b)]);
      }
    }
  });
  Step s;
  double sum = 0;
  for (int64_t c = 0; c < chunks; ++c) {
    s.moved += moved[size_t(c)];
    sum += sq[size_t(c)];
  }
  for (const auto& f : flipped) flips_.insert(flips_.end(), f.begin(), f.end());
  s.rmsChange = n ? std::sqrt(sum / double(n)) : 0.0;
  rebuild();
  return s;
}

}  // namespace osteo::segmentation
