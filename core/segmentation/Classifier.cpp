#include "segmentation/Classifier.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <atomic>
#include <cstdio>

#include "base/Parallel.h"

namespace osteo::segmentation {
namespace {

constexpr int64_t kSlab = 16;   // slices per slab
constexpr int kMinLeaf = 5;     // samples below which a node is not split
constexpr size_t kMostSamples = 50000;  // per class

// Box mean of half-widths r (along x, y and z), in place (at the borders over the voxels there are): along
// x by prefix sums of each row, along y and z by a window sliding over whole rows and planes, so the
// inner loops run over contiguous memory.
struct BoxScratch {
  std::vector<double> sum;
  std::vector<float> scale, acc, out;
};

// Only planes [zFrom, zTo) come out along z (the slab's own slices; its halo is input only).
void boxMean(std::vector<float>& v, const Index3& d, const std::array<int64_t, 3>& r, int64_t zFrom, int64_t zTo, BoxScratch& w) {
  std::vector<double>& sum = w.sum;
  std::vector<float>& scale = w.scale;
  sum.resize(size_t(d[0] + 1));
  scale.resize(size_t(d[0]));
  const int64_t rx = r[0];
  for (int64_t i = 0; i < d[0]; ++i) scale[size_t(i)] = 1.0f / float(std::min(d[0] - 1, i + rx) - std::max<int64_t>(0, i - rx) + 1);
  for (int64_t row = 0; row < d[1] * d[2]; ++row) {
    float* x = v.data() + row * d[0];
    for (int64_t i = 0; i < d[0]; ++i) sum[size_t(i + 1)] = sum[size_t(i)] + x[i];
    for (int64_t i = 0; i < d[0]; ++i)
      x[i] = float(sum[size_t(std::min(d[0] - 1, i + rx) + 1)] - sum[size_t(std::max<int64_t>(0, i - rx))]) * scale[size_t(i)];
  }
  // Along y (lines of nx within a plane) and z (planes of nx * ny): the same window over blocks,
  // for outputs [from, to). Float accumulators: the window adds and removes at most a few hundred
  // values, and float keeps the loops four wide; the drift stays far below a Hounsfield unit.
  auto slide = [](float* first, int64_t n, int64_t block, int64_t step, int64_t r, int64_t from, int64_t to,
                  std::vector<float>& acc, std::vector<float>& out) {
    acc.assign(size_t(block), 0.0f);
    out.resize(size_t((to - from) * block));
    const int64_t start = std::max<int64_t>(0, from - r);  // the window before output `from`, less its last
    for (int64_t i = start; i < std::min(n, from + r); ++i)
      for (int64_t q = 0; q < block; ++q) acc[size_t(q)] += first[i * step + q];
    for (int64_t i = from; i < to; ++i) {
      if (i + r < n)
        for (int64_t q = 0; q < block; ++q) acc[size_t(q)] += first[(i + r) * step + q];
      if (i - r - 1 >= start)
        for (int64_t q = 0; q < block; ++q) acc[size_t(q)] -= first[(i - r - 1) * step + q];
      const float scale = 1.0f / float(std::min(n - 1, i + r) - std::max<int64_t>(0, i - r) + 1);
      for (int64_t q = 0; q < block; ++q) out[size_t((i - from) * block + q)] = acc[size_t(q)] * scale;
    }
    for (int64_t i = from; i < to; ++i) std::copy_n(out.data() + (i - from) * block, block, first + i * step);
  };
  const int64_t plane = d[0] * d[1];
  for (int64_t k = 0; k < d[2]; ++k) slide(v.data() + k * plane, d[1], d[0], d[0], r[1], 0, d[1], w.acc, w.out);
  slide(v.data(), d[2], plane, plane, r[2], zFrom, zTo, w.acc, w.out);
}

// The three boxes' half-widths in voxels along x, y and z. On the training scan's grid 1, 3 and 7 in
// the slice and 1, 3 and 3 across (slices are mostly thicker than pixels are wide): the widest tells
// a bone's wall from a vessel as bright, around the wall lies more bone. On a scan of another voxel
// size the same millimetres, so that a stored model's features mean there what they meant where it
// learned them.
struct Radii {
  std::array<std::array<int64_t, 3>, 3> box;
  int64_t halo;  // slices each slab reads beyond its own: the deepest box, the 3x3x3 one's gradient
};

constexpr std::array<std::array<int64_t, 3>, 3> kTrainedRadii = {{{1, 1, 1}, {3, 3, 3}, {7, 7, 3}}};
constexpr double kFarthestRescale = 4;  // a model on voxels more than 4 times finer or coarser is refused

Result<Radii> radiiFor(const Forest& forest, const Vec3& spacing) {
  Radii r{kTrainedRadii, 0};
  if (forest.spacingMm[0] > 0)
    for (int a = 0; a < 3; ++a) {
      const double scale = forest.spacingMm[size_t(a)] / spacing[a];
      if (!(scale <= kFarthestRescale && scale >= 1 / kFarthestRescale)) {
        char why[200];
        std::snprintf(why, sizeof why,
                      "classify: the model learned on voxels of %.3g mm along %c, this scan's are %.3g mm: more than %g times "
                      "finer or coarser, paint strokes and train it on this scan",
                      forest.spacingMm[size_t(a)], "xyz"[a], spacing[a], kFarthestRescale);
        return badInput(why);
      }
      for (size_t b = 0; b < 3; ++b) r.box[b][size_t(a)] = std::max<int64_t>(1, std::lround(double(kTrainedRadii[b][size_t(a)]) * scale));
    }
  r.halo = std::max({r.box[0][2] + 1, r.box[1][2], r.box[2][2]});
  return r;
}

}  // namespace

// The features of slices [k0, k1) of `image`, feature-major: f[c][voxel of the slab]. One per
// worker, reused slab after slab: fresh buffers for every slab cost more in page faults than the
// filters themselves.
struct SlabFeatures {
  std::array<std::vector<float>, kClassifierFeatures> f;
  std::vector<float> x, m1, s1, m3, s3, m7, s7;
  std::array<BoxScratch, 6> scratch;
  // `spread`: the six box means over the workers (one slice's preview; whole volumes spread slabs).
  void compute(const image::FloatVolume& image, int64_t k0, int64_t k1, const Radii& radii, bool spread = false);
};

void SlabFeatures::compute(const image::FloatVolume& image, int64_t k0, int64_t k1, const Radii& radii, bool spread) {
  const Index3 d = image.geom.dims;
  const int64_t z0 = std::max<int64_t>(0, k0 - radii.halo), z1 = std::min(d[2], k1 + radii.halo);
  const Index3 e{d[0], d[1], z1 - z0};
  const int64_t plane = d[0] * d[1];
  const size_t n = size_t(plane * e[2]);
  x.assign(image.data.begin() + z0 * plane, image.data.begin() + z1 * plane);
  s1.resize(n);
  for (size_t i = 0; i < n; ++i) s1[i] = x[i] * x[i];
  m1 = x;
  m3 = x;
  s3 = s1;
  m7 = x;
  s7 = s1;
  const std::array<std::vector<float>*, 6> boxes = {&m1, &s1, &m3, &s3, &m7, &s7};
  // The slab's own slices come out of each box; the 3x3x3 mean one more on each side, for its gradient.
  auto box = [&](int64_t b) {
    const int64_t grow = b == 0 ? 1 : 0;
    boxMean(*boxes[size_t(b)], e, radii.box[size_t(b / 2)], std::max<int64_t>(0, k0 - z0 - grow), std::min(e[2], k1 - z0 + grow),
            scratch[size_t(b)]);
  };
  if (spread) parallelFor(0, 6, box);
  else
    for (int64_t b = 0; b < 6; ++b) box(b);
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
        out.f[6][q] = m7[size_t(o)];
        out.f[7][q] = std::sqrt(std::max(0.0f, s7[size_t(o)] - m7[size_t(o)] * m7[size_t(o)]));
      }
}

namespace {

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

image::LabelVolume strokesFrom(const image::LabelVolume& labels, const image::Box& box, uint8_t bone, uint8_t notBone) {
  image::LabelVolume s = image::crop(labels, box);
  for (uint8_t& v : s.data) v = !v ? 0 : v == bone ? 1 : v == notBone ? 2 : 0;  // background is never a class
  return s;
}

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
  Forest forest;
  forest.spacingMm = {image.geom.spacing[0], image.geom.spacing[1], image.geom.spacing[2]};
  const Radii radii = *radiiFor(forest, image.geom.spacing);
  std::vector<Samples> per(slices.size());
  parallelFor(0, int64_t(slices.size()), [&](int64_t n) {
    if (ctx.cancelled()) return;
    const int64_t k = slices[size_t(n)];
    SlabFeatures f;
    f.compute(image, k, k + 1, radii);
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

namespace {

// 2p - 1 of the slab's voxels [q0, q1) into out[0, q1 - q0): tree by tree over blocks of voxels, so
// that one tree's nodes stay in the first-level cache (voxel by voxel, all trees' nodes would not).
// A voxel's bone fraction is the mean of the leaves it reaches, summed over the trees in order.
void predict(const Forest& forest, const SlabFeatures& f, int64_t q0, int64_t q1, float* out) {
  constexpr int64_t kBlock = 2048;
  std::array<const float*, kClassifierFeatures> feature;
  for (int c = 0; c < kClassifierFeatures; ++c) feature[size_t(c)] = f.f[size_t(c)].data();
  std::array<float, kBlock> sum;
  for (int64_t b = q0; b < q1; b += kBlock) {
    const int64_t n = std::min(kBlock, q1 - b);
    std::fill_n(sum.begin(), n, 0.0f);
    for (const auto& tree : forest.trees) {
      const ForestNode* t = tree.data();
      auto down = [&](int32_t at, int64_t q) {  // one level; a leaf stays where it is
        const ForestNode& node = t[at];
        return node.feature < 0 ? at : node.left + int32_t(!(feature[size_t(node.feature)][q] < node.threshold));
      };
      int64_t v = 0;
      // Four voxels walk the tree side by side: each walk is a chain of dependent loads, and four
      // chains keep the core busy where one would wait on every load.
      for (; v + 4 <= n; v += 4) {
        const int64_t q = b + v;
        int32_t a0 = 0, a1 = 0, a2 = 0, a3 = 0;
        while (t[a0].feature >= 0 || t[a1].feature >= 0 || t[a2].feature >= 0 || t[a3].feature >= 0) {
          a0 = down(a0, q);
          a1 = down(a1, q + 1);
          a2 = down(a2, q + 2);
          a3 = down(a3, q + 3);
        }
        sum[size_t(v)] += t[a0].bone;
        sum[size_t(v + 1)] += t[a1].bone;
        sum[size_t(v + 2)] += t[a2].bone;
        sum[size_t(v + 3)] += t[a3].bone;
      }
      for (; v < n; ++v) {
        int32_t at = 0;
        while (t[at].feature >= 0) at = down(at, b + v);
        sum[size_t(v)] += t[at].bone;
      }
    }
    const float trees = float(forest.trees.size());
    for (int64_t v = 0; v < n; ++v) out[b - q0 + v] = 2.0f * (sum[size_t(v)] / trees) - 1.0f;
  }
}

}  // namespace

Result<image::FloatVolume> classify(const image::FloatVolume& image, const Forest& forest, const TaskContext& ctx) {
  if (forest.empty()) return badInput("classify: there is no model: paint strokes and train first");
  const auto radii = radiiFor(forest, image.geom.spacing);
  if (!radii) return radii.error();
  const Index3 d = image.geom.dims;
  const int64_t plane = d[0] * d[1], slabs = (d[2] + kSlab - 1) / kSlab;
  image::FloatVolume out(image.geom);
  std::atomic<int64_t> done{0};
  const int64_t workers = std::min<int64_t>(workerCount(), slabs);
  parallelFor(0, workers, [&](int64_t w) {
    SlabFeatures f;
    for (int64_t b = w; b < slabs && !ctx.cancelled(); b += workers) {
      const int64_t k0 = b * kSlab, k1 = std::min(d[2], k0 + kSlab);
      f.compute(image, k0, k1, *radii);
      predict(forest, f, 0, (k1 - k0) * plane, out.data.data() + k0 * plane);
      ctx.progress(double(++done) / double(slabs), "classifying");
    }
  });
  if (ctx.cancelled()) return cancelledError();
  return out;
}

Result<image::FloatVolume> classifyIn(const image::ScanVolume& scan, const image::Box& box, const Forest& forest,
                                      const TaskContext& ctx) {
  return classify(image::cropAs<float>(scan, box), forest, ctx);
}

SlicePreview::SlicePreview() : features_(std::make_unique<SlabFeatures>()) {}
SlicePreview::~SlicePreview() = default;

std::vector<float> SlicePreview::classify(const image::FloatVolume& image, const Forest& forest, int64_t k) {
  const int64_t plane = image.geom.dims[0] * image.geom.dims[1];
  std::vector<float> out(size_t(plane), -1.0f);
  const auto radii = radiiFor(forest, image.geom.spacing);
  if (forest.empty() || !radii || k < 0 || k >= image.geom.dims[2]) return out;  // a model classify refuses: no bone
  SlabFeatures& f = *features_;
  f.compute(image, k, k + 1, *radii, true);
  const int64_t rows = image.geom.dims[1], row = image.geom.dims[0];
  parallelFor(0, rows, [&](int64_t j) { predict(forest, f, j * row, (j + 1) * row, out.data() + j * row); });  // keeps up with the mouse
  return out;
}

std::vector<float> classifySlice(const image::FloatVolume& image, const Forest& forest, int64_t k) {
  return SlicePreview().classify(image, forest, k);
}

}  // namespace osteo::segmentation
