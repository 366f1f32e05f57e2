#include "segmentation/NarrowBand.h"

#include <algorithm>
#include <cmath>

#include "base/Parallel.h"

namespace osteo::segmentation {
namespace {

constexpr int kLayers = 2;  // layers of h either side of the crossing: the PDE's stencil reaches two
constexpr int64_t kChunk = 4096;    // fixed chunks: sums come out the same whatever the thread count

double smallestSpacing(const Geometry& g) { return std::min({g.spacing[0], g.spacing[1], g.spacing[2]}); }

}  // namespace

float NarrowBand::farFor(const Geometry& g) { return float((kLayers + 1) * smallestSpacing(g)); }

NarrowBand::NarrowBand(BlockLevelSet phi, std::shared_ptr<const SpeedField> speed, int64_t pad)
    : phi_(std::move(phi)), speed_(std::move(speed)), pad_(pad) {
  const Geometry& g = speed_->grid();
  speedDims_ = g.dims;
  h_ = smallestSpacing(g);
  for (int a = 0; a < 3; ++a) sc_[a] = 1 / g.spacing[a];
  rebuild();
}

void NarrowBand::restart(BlockLevelSet phi) {
  flips_.clear();
  band_.clear();
  phi_ = std::move(phi);
  rebuild();
}

NarrowBand::Site NarrowBand::siteOf(const Index3& c) const {
  const Index3& d = speedDims_;
  const int64_t i = std::clamp<int64_t>(c[0] - pad_, 0, d[0] - 1), j = std::clamp<int64_t>(c[1] - pad_, 0, d[1] - 1),
                k = std::clamp<int64_t>(c[2] - pad_, 0, d[2] - 1);
  return {i, j, k, speed_->at(i, j, k)};
}

// Voxels that may carry the band: all but the grid's outermost (their neighbours must exist).
bool NarrowBand::interior(int64_t o) const {
  const Index3 c = phi_.coords(o), &d = phi_.dims();
  return c[0] > 0 && c[1] > 0 && c[2] > 0 && c[0] + 1 < d[0] && c[1] + 1 < d[1] && c[2] + 1 < d[2];
}

void NarrowBand::rebuild() {
  BlockLevelSet& ls = phi_;
  // The zero crossing: voxels with a face neighbour on the other side. The first time, every voxel
  // of a stored block is looked at (a constant block lies on one side, its neighbours' voxels too);
  // later only the band (the contour never leaves it between rebuilds).
  auto crossing = [&](int64_t o) {
    const bool in = ls.phi(o) <= 0;
    for (int a = 0; a < 3; ++a)
      if ((ls.phi(ls.down(o, a)) <= 0) != in || (ls.phi(ls.up(o, a)) <= 0) != in) return true;
    return false;
  };
  std::vector<std::vector<int64_t>> found;
  if (band_.empty()) {
    const int64_t blocks = ls.blockCount();
    found.resize(size_t(blocks));
    parallelFor(0, blocks, [&](int64_t b) {
      if (!ls.stored(b)) return;
      for (int64_t o = b * BlockLevelSet::kCells; o < (b + 1) * BlockLevelSet::kCells; ++o)
        if (interior(o) && crossing(o)) found[size_t(b)].push_back(o);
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
  const float far = ls.far();
  for (int64_t o : zero) ls.layerAt(o) = -1;
  for (int64_t o : band_)
    if (ls.layer(o) != -1) {
      ls.phiAt(o) = ls.phi(o) <= 0 ? -far : far;
      ls.layerAt(o) = 0;
    }
  band_ = zero;
  for (int64_t o : zero) ls.layerAt(o) = 1;
  // Layers 1..kLayers: the face neighbours of the last layer, each valued from its neighbours in it
  // (a pull, so the order voxels are found in does not matter), sorted to keep the band's order fixed.
  std::vector<int64_t> last = zero;
  for (int l = 1; l <= kLayers; ++l) {
    std::vector<int64_t> next;
    for (int64_t o : last)
      for (int a = 0; a < 3; ++a)
        for (int64_t q : {ls.down(o, a), ls.up(o, a)})
          if (ls.layer(q) == 0 && interior(q)) {
            ls.layerAt(q) = int8_t(l + 1);
            next.push_back(q);
          }
    std::sort(next.begin(), next.end());
    std::vector<float> value(next.size());
    parallelFor(0, int64_t(next.size()), [&](int64_t n) {
      const int64_t q = next[size_t(n)];
      float nearest = far;
      for (int a = 0; a < 3; ++a)
        for (int64_t p : {ls.down(q, a), ls.up(q, a)})
          if (ls.layer(p) == l) nearest = std::min(nearest, std::abs(ls.phi(p)));
      value[size_t(n)] = ls.phi(q) <= 0 ? -(nearest + float(h_)) : nearest + float(h_);
    });
    for (size_t n = 0; n < next.size(); ++n) ls.storedPhi(next[n]) = value[n];
    // The crossing (found in band or block order) and each layer are sorted: merging them keeps
    // the band sorted in linear time.
    std::vector<int64_t> merged(band_.size() + next.size());
    std::merge(band_.begin(), band_.end(), next.begin(), next.end(), merged.begin());
    band_ = std::move(merged);
    last = std::move(next);
  }
  // Blocks the band has left go back to being constant.
  inBand_.assign(size_t(ls.blockCount()), 0);
  for (int64_t o : band_) ++inBand_[size_t(o >> 9)];
  ls.release(inBand_);
  front_ = std::move(zero);
  update_.assign(front_.size(), 0.0f);
}

// The propagation at the contour point nearest voxel c, linearly interpolated (ITK's sparse field
// with its default InterpolateSurfaceLocation): a voxel just outside a thin bright wall moves with
// the wall's speed, not its own, so fronts run along thin cortex as ITK's do. The nearest point is
// c - phi grad phi / |grad phi|^2, the gradient taken towards the contour where it lies between
// two neighbours (ITK's choice). up, down: phi at the face neighbours; own: c's site.
float NarrowBand::speedAtSurface(const Index3& c, const Site& own, float v, const float* up, const float* down) const {
  if (v == 0) return propagation(own);
  const Index3& d = phi_.dims();
  double g[3], g2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double u = up[a], w = down[a];
    if (u * w >= 0) g[a] = std::abs(u - v) > std::abs(v - w) ? u - v : v - w;
    else g[a] = u * v < 0 ? u - v : v - w;
    g2 += g[a] * g[a];
  }
  int64_t base[3];
  double w[3];
  for (int a = 0; a < 3; ++a) {
    const double at = double(c[a]) - g[a] * v / (g2 + 1e-9);
    if (at < 0 || at > double(d[a] - 1)) return propagation(own);  // off the grid: the voxel's own, as ITK
    base[a] = std::min<int64_t>(int64_t(at), d[a] - 2);
    w[a] = at - double(base[a]);
  }
  double f = 0;
  for (int corner = 0; corner < 8; ++corner) {
    double weight = 1;
    Index3 at;
    for (int a = 0; a < 3; ++a) {
      const bool high = corner >> a & 1;
      weight *= high ? w[a] : 1 - w[a];
      at[size_t(a)] = base[a] + (high ? 1 : 0);
    }
    if (weight > 0) f += weight * propagation(siteOf(at));
  }
  return float(f);
}

NarrowBand::Step NarrowBand::iterate() {
  const BlockLevelSet& ls = phi_;
  const double* sc = sc_;
  const int64_t n = int64_t(front_.size()), chunks = (n + kChunk - 1) / kChunk;
  if (n == 0) return {};  // the contour has vanished (a bubble where the speed is negative throughout)
  std::vector<double> maxProp(size_t(chunks), 0.0), maxCurv(size_t(chunks), 0.0), maxAdv(size_t(chunks), 0.0);
  // The updates of the crossing voxels from the level set as it is (ITK's LevelSetFunction::ComputeUpdate).
  parallelFor(0, chunks, [&](int64_t ch) {
    for (int64_t b = ch * kChunk; b < std::min(n, (ch + 1) * kChunk); ++b) {
      const int64_t o = front_[size_t(b)];
      const Index3 c = ls.coords(o);
      const float v = ls.phi(o);
      float up[3], down[3];
      int64_t upAt[3], downAt[3];
      double dx[3], dxx[3][3], fwd[3], bwd[3], g2 = 1e-6;
      for (int a = 0; a < 3; ++a) {
        upAt[a] = ls.up(o, a);
        downAt[a] = ls.down(o, a);
        up[a] = ls.phi(upAt[a]);
        down[a] = ls.phi(downAt[a]);
        dx[a] = 0.5 * (double(up[a]) - down[a]) * sc[a];
        dxx[a][a] = (double(up[a]) + down[a] - 2.0 * v) * sc[a] * sc[a];
        fwd[a] = (double(up[a]) - v) * sc[a];
        bwd[a] = (double(v) - down[a]) * sc[a];
        g2 += dx[a] * dx[a];
      }
      for (int a = 0; a < 3; ++a)
        for (int e = a + 1; e < 3; ++e)
          dxx[a][e] = dxx[e][a] = 0.25 *
                                  (ls.phi(ls.down(downAt[a], e)) - ls.phi(ls.up(downAt[a], e)) -
                                   ls.phi(ls.down(upAt[a], e)) + ls.phi(ls.up(upAt[a], e))) *
                                  sc[a] * sc[e];
      const Site own = siteOf(c);
      double curvature = 0;
      const float weight = speed_->curvature(own.stored);
      if (weight != 0) {
        double k = 0;
        for (int a = 0; a < 3; ++a)
          for (int e = 0; e < 3; ++e)
            if (e != a) k += dxx[e][e] * dx[a] * dx[a] - dx[a] * dx[e] * dxx[a][e];
        curvature = k / g2 * weight;
      }
      const double f = speedAtSurface(c, own, v, up, down);
      double grad = 0;
      for (int a = 0; a < 3; ++a) {
        const double lo = f > 0 ? std::max(bwd[a], 0.0) : std::min(bwd[a], 0.0);
        const double hi = f > 0 ? std::min(fwd[a], 0.0) : std::max(fwd[a], 0.0);
        grad += lo * lo + hi * hi;
      }
      // Advection along the potential's gradient (central differences), upwind as ITK's.
      double advection = 0;
      if (speed_->advects())
        for (int a = 0; a < 3; ++a) {
          Index3 hi = c, lo = c;
          ++hi[size_t(a)];
          --lo[size_t(a)];
          const double field = 0.5 * (double(speed_->advection(siteOf(hi).stored)) - speed_->advection(siteOf(lo).stored)) * sc[a];
          advection += field * (field > 0 ? bwd[a] : fwd[a]);
          maxAdv[size_t(ch)] = std::max(maxAdv[size_t(ch)], std::abs(field));
        }
      update_[size_t(b)] = float(curvature - f * std::sqrt(grad) - advection);
      maxProp[size_t(ch)] = std::max(maxProp[size_t(ch)], std::abs(f));
      maxCurv[size_t(ch)] = std::max(maxCurv[size_t(ch)], std::abs(curvature));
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
  parallelFor(0, chunks, [&](int64_t ch) {
    for (int64_t b = ch * kChunk; b < std::min(n, (ch + 1) * kChunk); ++b) {
      float& v = phi_.storedPhi(front_[size_t(b)]);
      const float change = float(dt) * update_[size_t(b)];
      sq[size_t(ch)] += double(change) * change;
      const bool wasIn = v <= 0;
      v += change;
      if ((v <= 0) != wasIn) {
        ++moved[size_t(ch)];
        if (recording_) flipped[size_t(ch)].push_back(front_[size_t(b)]);
      }
    }
  });
  Step s;
  double sum = 0;
  for (int64_t c = 0; c < chunks; ++c) {
    s.moved += moved[size_t(c)];
    sum += sq[size_t(c)];
  }
  // Flips are kept on the speed's grid (the padding's voxels are not the caller's).
  for (const auto& f : flipped)
    for (int64_t o : f) {
      const Index3 c = phi_.coords(o);
      bool inside = true;
      for (int a = 0; a < 3; ++a) inside = inside && c[a] >= pad_ && c[a] - pad_ < speedDims_[a];
      if (inside) flips_.push_back((c[0] - pad_) + speedDims_[0] * ((c[1] - pad_) + speedDims_[1] * (c[2] - pad_)));
    }
  s.rmsChange = n ? std::sqrt(sum / double(n)) : 0.0;
  rebuild();
  return s;
}

}  // namespace osteo::segmentation
