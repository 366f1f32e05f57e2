#include "segmentation/Classifier.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <atomic>

#include "base/Parallel.h"

namespace osteo::segmentation {
namespace {

constexpr int64_t kHalo = 3;    // the 7x7x7 box; the gradient of the 3x3x3 mean needs 2
constexpr int64_t kSlab = 16;   // slices per slab
constexpr int kMinLeaf = 5;     // samples below which a node is not split
constexpr size_t kMostSamples = 50000;  // per class

// Box mean of radius r along every axis, in place (at the borders over the voxels there are): along
// x by prefix sums of each row, along y and z by a window sliding over whole rows and planes, so the
// inner loops run over contiguous memory.
struct BoxScratch {
  std::vector<double> sum;
  std::vector<float> scale, acc, out;
};

void boxMean(std::vector<float>& v, const Index3& d, int64_t r, BoxScratch& w) {
  std::vector<double>& sum = w.sum;
  std::vector<float>& scale = w.scale;
  sum.resize(size_t(d[0] + 1));
  scale.resize(size_t(d[0]));
  for (int64_t i = 0; i < d[0]; ++i) scale[size_t(i)] = 1.0f / float(std::min(d[0] - 1, i + r) - std::max<int64_t>(0, i - r) + 1);
  for (int64_t row = 0; row < d[1] * d[2]; ++row) {
    float* x = v.data() + row * d[0];
    for (int64_t i = 0; i < d[0]; ++i) sum[size_t(i + 1)] = sum[size_t(i)] + x[i];
    for (int64_t i = 0; i < d[0]; ++i)
      x[i] = float(sum[size_t(std::min(d[0] - 1, i + r) + 1)] - sum[size_t(std::max<int64_t>(0, i - r))]) * scale[size_t(i)];
  }
  // Along y (lines of nx within a plane) and z (planes of nx * ny): the same window over blocks.
  // Float accumulators: the window adds and removes at most a few hundred values, and float keeps the
  // loops four wide; the drift stays far below a Hounsfield unit.
  auto slide = [&r](float* first, int64_t n, int64_t block, int64_t step, std::vector<float>& acc, std::vector<float>& out) {
    acc.assign(size_t(block), 0.0f);
    out.resize(size_t(n * block));
    for (int64_t i = 0; i < std::min(n, r); ++i)
      for (int64_t q = 0; q < block; ++q) acc[size_t(q)] += first[i * step + q];
    for (int64_t i = 0; i < n; ++i) {
      if (i + r < n)
        for (int64_t q = 0; q < block; ++q) acc[size_t(q)] += first[(i + r) * step + q];
      if (i - r - 1 >= 0)
        for (int64_t q = 0; q < block; ++q) acc[size_t(q)] -= first[(i - r - 1) * step + q];
      const float scale = 1.0f / float(std::min(n - 1, i + r) - std::max<int64_t>(0, i - r) + 1);
      for (int64_t q = 0; q < block; ++q) out[size_t(i * block + q)] = acc[size_t(q)] * scale;
    }
    for (int64_t i = 0; i < n; ++i) std::copy_n(out.data() + i * block, block, first + i * step);
  };
  const int64_t plane = d[0] * d[1];
  for (int64_t k = 0; k < d[2]; ++k) slide(v.data() + k * plane, d[1], d[0], d[0], w.acc, w.out);
  slide(v.data(), d[2], plane, plane, w.acc, w.out);
}

// The features of slices [k0, k1) of `image`, feature-major: f[c][voxel of the slab]. One per
// worker, reused slab after slab: fresh buffers for every slab cost more in page faults than the
// filters themselves.
struct SlabFeatures {
  std::array<std::vector<float>, kClassifierFeatures> f;
  std::vector<float> x, m1, s1, m3, s3;
  BoxScratch scratch;
  void compute(const image::FloatVolume& image, int64_t k0, int64_t k1);
};

void SlabFeatures::compute(const image::FloatVolume& image, int64_t k0, int64_t k1) {
  const Index3 d = image.geom.dims;
  const int64_t z0 = std::max<int64_t>(0, k0 - kHalo), z1 = std::min(d[2], k1 + kHalo);
  const Index3 e{d[0], d[1], z1 - z0};
  const int64_t plane = d[0] * d[1];
  const size_t n = size_t(plane * e[2]);
  x.assign(image.data.begin() + z0 * plane, image.data.begin() + z1 * plane);
  s1.resize(n);
  for (size_t i = 0; i < n; ++i) s1[i] = x[i] * x[i];
  m1 = x;
  m3 = x;
  s3 = s1;
  boxMean(m1, e, 1, scratch);
  boxMean(s1, e, 1, scratch);
  boxMean(m3, e, 3, scratch);
  boxMean(s3, e, 3, scratch);
  const size_t count = size_t(plane * (k1 - k0));
  for (auto& c : f) c.resize(count);
  auto& out = *this;
  // 1 / (steps * spacing) of a central difference by its steps (0 at a one-voxel axis: no gradient).
  float inverse[3][3];
  for (int a = 0; a < 3; ++a)
    for (int n = 0; n < 3; ++n) inverse[a][n] = n ? float(1.0 / (n * image.geom.spacing[a])) : 0.0f;
  for (int64_t k = k0; k < k1; ++k)
    for (int64_t j = 0; j < d[1]; ++j)
      for (int64_t i = 0; i < d[0]; ++i) {
        const int64_t o = i + d[0] * (j + d[1] * (k - z0));
        const size_t q = size_t(i + d[0] * (j + d[1] * (k - k0)));
        out.f[0][q] = x[size_t(o)];
        out.f[1][q] = m1[size_t(o)];
        out.f[2][q] = std::sqrt(std::max(0.0f, s1[size_t(o)] - m1[size_t(o)] * m1[size_t(o)]));
        out.f[3][q] = m3[size_t(o)];
        out.f[4][q] = std::sqrt(std::max(0.0f, s3[size_t(o)] - m3[size_t(o)] * m3[size_t(o)]));
        const int64_t ix[3] = {i, j, k - z0}, st[3] = {1, d[0], plane};
        float g2 = 0;
        for (int a = 0; a < 3; ++a) {
          const bool down = ix[a] > 0, up = ix[a] + 1 < e[a];
          const int64_t lo = down ? o - st[a] : o, hi = up ? o + st[a] : o;
          const float g = (m1[size_t(hi)] - m1[size_t(lo)]) * inverse[a][int(down) + int(up)];
          g2 += g * g;
        }
        out.f[5][q] = std::sqrt(g2);
      }
}

// A small, seeded generator: the same forest on every platform and standard library.
struct Random {
  uint64_t s;
  uint64_t next() {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    return s;
  }
  double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
  int below(int n) { return int(next() % uint64_t(n)); }
};

struct Samples {
  std::vector<std::array<float, kClassifierFeatures>> x;
  std::vector<uint8_t> bone;
};

double gini(double bone, double total) {
  if (total <= 0) return 0;
  const double p = bone / total;
  return total * 2 * p * (1 - p);
}

void grow(std::vector<ForestNode>& tree, int32_t at, std::vector<int32_t>& idx, size_t lo, size_t hi, int depth,
          const Samples& s, const ClassifyParams& p, Random& rng) {
  double bone = 0;
  for (size_t i = lo; i < hi; ++i) bone += s.bone[size_t(idx[i])];
  const double total = double(hi - lo);
  tree[size_t(at)].bone = float(bone / total);
  if (depth >= p.depth || hi - lo < size_t(2 * kMinLeaf) || bone == 0 || bone == total) return;
  // Extremely randomised split: a random threshold in each of a few random features, the best kept.
  double bestScore = gini(bone, total);
  int bestFeature = -1;
  float bestThreshold = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const int f = rng.below(kClassifierFeatures);
    float mn = s.x[size_t(idx[lo])][size_t(f)], mx = mn;
    for (size_t i = lo; i < hi; ++i) {
      mn = std::min(mn, s.x[size_t(idx[i])][size_t(f)]);
      mx = std::max(mx, s.x[size_t(idx[i])][size_t(f)]);
    }
    if (!(mx > mn)) continue;
    const float t = float(mn + (mx - mn) * rng.uniform());
    double lb = 0, ln = 0;
    for (size_t i = lo; i < hi; ++i)
      if (s.x[size_t(idx[i])][size_t(f)] < t) {
        ++ln;
        lb += s.bone[size_t(idx[i])];
      }
    if (ln < kMinLeaf || total - ln < kMinLeaf) continue;
    const double score = gini(lb, ln) + gini(bone - lb, total - ln);
    if (score < bestScore) {
      bestScore = score;
      bestFeature = f;
      bestThreshold = t;
    }
  }
  if (bestFeature < 0) return;
  const auto mid = std::partition(idx.begin() + long(lo), idx.begin() + long(hi),
                                  [&](int32_t i) { return s.x[size_t(i)][size_t(bestFeature)] < bestThreshold; });
  const size_t split = size_t(mid - idx.begin());
  const int32_t left = int32_t(tree.size());
  tree[size_t(at)].feature = bestFeature;
  tree[size_t(at)].threshold = bestThreshold;
  tree[size_t(at)].left = left;
  tree.resize(tree.size() + 2);
  grow(tree, left, idx, lo, split, depth + 1, s, p, rng);
  grow(tree, left + 1, idx, split, hi, depth + 1, s, p, rng);
}

Status checkParams(const ClassifyParams& p) {
  if (p.trees < 1 || p.trees > 200) return badInput("classify: trees must be 1..200");
  if (p.depth < 1 || p.depth > 20) return badInput("classify: depth must be 1..20");
  return ok();
}

}  // namespace

Result<Forest> trainForest(const image::FloatVolume& image, const image::LabelVolume& strokes, const ClassifyParams& p,
                           const TaskContext& ctx) {
  if (auto c = checkParams(p); !c) return c.error();
  if (!image.geom.sameGrid(strokes.geom)) return badInput("classify: the strokes are not on the scan's grid");
  const Index3 d = image.geom.dims;
  const int64_t plane = d[0] * d[1];
  std::array<int64_t, 3> count{};
  for (uint8_t v : strokes.data) ++count[std::min<uint8_t>(v, 2)];
  if (!count[1] || !count[2]) return badInput("classify: paint strokes of both bone (1) and not bone (2)");
  // Every k-th stroke voxel of a class, so that each gives at most kMostSamples samples.
  const int64_t every[3] = {1, std::max<int64_t>(1, count[1] / int64_t(kMostSamples)), std::max<int64_t>(1, count[2] / int64_t(kMostSamples))};
  // The features of each slice holding strokes (in parallel), their samples kept in slice order.
  std::vector<int64_t> slices;
  for (int64_t k = 0; k < d[2]; ++k)
    if (std::any_of(strokes.data.begin() + k * plane, strokes.data.begin() + (k + 1) * plane,
                    [](uint8_t v) { return v == 1 || v == 2; }))
      slices.push_back(k);
  std::vector<std::array<int64_t, 3>> before(slices.size());  // class counts before each slice (subsampling)
  std::array<int64_t, 3> running{};
  for (size_t n = 0; n < slices.size(); ++n) {
    before[n] = running;
    for (int64_t o = slices[n] * plane; o < (slices[n] + 1) * plane; ++o) ++running[std::min<uint8_t>(strokes.data[size_t(o)], 2)];
  }
  std::vector<Samples> per(slices.size());
  parallelFor(0, int64_t(slices.size()), [&](int64_t n) {
    if (ctx.cancelled()) return;
    const int64_t k = slices[size_t(n)];
    SlabFeatures f;
    f.compute(image, k, k + 1);
    std::array<int64_t, 3> seen = before[size_t(n)];
    for (int64_t q = 0; q < plane; ++q) {
      const uint8_t c = strokes.data[size_t(k * plane + q)];
      if (c != 1 && c != 2) continue;
      if (seen[c]++ % every[c]) continue;
      std::array<float, kClassifierFeatures> x;
      for (int i = 0; i < kClassifierFeatures; ++i) x[size_t(i)] = f.f[size_t(i)][size_t(q)];
      per[size_t(n)].x.push_back(x);
      per[size_t(n)].bone.push_back(c == 1);
    }
  });
  if (ctx.cancelled()) return cancelledError();
  Samples s;
  for (auto& p1 : per) {
    s.x.insert(s.x.end(), p1.x.begin(), p1.x.end());
    s.bone.insert(s.bone.end(), p1.bone.begin(), p1.bone.end());
  }
  Forest forest;
  forest.trees.resize(size_t(p.trees));
  parallelFor(0, p.trees, [&](int64_t t) {
    Random rng{0x9E3779B97F4A7C15ull * uint64_t(t + 1)};
    std::vector<int32_t> idx(s.x.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = int32_t(i);
    auto& tree = forest.trees[size_t(t)];
    tree.resize(1);
    grow(tree, 0, idx, 0, idx.size(), 0, s, p, rng);
  });
  return forest;
}

Result<image::FloatVolume> classify(const image::FloatVolume& image, const Forest& forest, const TaskContext& ctx) {
  if (forest.empty()) return badInput("classify: there is no model: paint strokes and train first");
  const Index3 d = image.geom.dims;
  const int64_t plane = d[0] * d[1], slabs = (d[2] + kSlab - 1) / kSlab;
  image::FloatVolume out(image.geom);
  std::atomic<int64_t> done{0};
  const int64_t workers = std::min<int64_t>(workerCount(), slabs);
  parallelFor(0, workers, [&](int64_t w) {
    SlabFeatures f;
    std::array<float, kClassifierFeatures> x;
    for (int64_t b = w; b < slabs && !ctx.cancelled(); b += workers) {
      const int64_t k0 = b * kSlab, k1 = std::min(d[2], k0 + kSlab);
      f.compute(image, k0, k1);
      for (int64_t q = 0; q < (k1 - k0) * plane; ++q) {
        for (int c = 0; c < kClassifierFeatures; ++c) x[size_t(c)] = f.f[size_t(c)][size_t(q)];
        out.data[size_t(k0 * plane + q)] = 2.0f * forest.probability(x.data()) - 1.0f;
      }
      ctx.progress(double(++done) / double(slabs), "classifying");
    }
  });
  if (ctx.cancelled()) return cancelledError();
  return out;
}

std::vector<float> classifySlice(const image::FloatVolume& image, const Forest& forest, int64_t k) {
  const int64_t plane = image.geom.dims[0] * image.geom.dims[1];
  std::vector<float> out(size_t(plane), -1.0f);
  if (forest.empty() || k < 0 || k >= image.geom.dims[2]) return out;
  SlabFeatures f;
  f.compute(image, k, k + 1);
  parallelFor(0, image.geom.dims[1], [&](int64_t j) {  // rows: the preview must keep up with the mouse
    std::array<float, kClassifierFeatures> x;
    for (int64_t q = j * image.geom.dims[0]; q < (j + 1) * image.geom.dims[0]; ++q) {
      for (int c = 0; c < kClassifierFeatures; ++c) x[size_t(c)] = f.f[size_t(c)][size_t(q)];
      out[size_t(q)] = 2.0f * forest.probability(x.data()) - 1.0f;
    }
  });
  return out;
}

}  // namespace osteo::segmentation
