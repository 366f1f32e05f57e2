#include "segmentation/Solidify.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "base/Parallel.h"
#include "image/Crop.h"
#include "image/DistanceTransform.h"
#include "segmentation/LabelTable.h"

namespace osteo::segmentation {
namespace {

// The label's bounding box grown by `pad` voxels per axis, inside the scan.
struct Box {
  Index3 lo{0, 0, 0}, n{0, 0, 0};
  int64_t count() const { return n[0] * n[1] * n[2]; }
  int64_t at(int64_t i, int64_t j, int64_t k) const { return i + n[0] * (j + n[1] * k); }
};

// Fills, in place, the background of `solid` that cannot be reached from the box's faces lying
// inside the scan (the faces on the scan's edge are closed: there the scan cuts the bone), through
// 6-neighbours in 3D, or 4-neighbours within axial slice `slice` when it is >= 0.
void fillEnclosed(std::vector<uint8_t>& solid, const Box& b, const Index3& dims, int64_t slice) {
  const bool planar = slice >= 0;
  const int64_t plane = b.n[0] * b.n[1];
  const int64_t first = planar ? slice * plane : 0, count = planar ? plane : b.count();
  std::vector<uint8_t> reached(size_t(count), 0);
  std::vector<int64_t> stack;
  auto seed = [&](int64_t o) {  // o: offset in the box
    if (!solid[size_t(o)] && !reached[size_t(o - first)]) {
      reached[size_t(o - first)] = 1;
      stack.push_back(o);
    }
  };
  const int64_t k0 = planar ? slice : 0, k1 = planar ? slice : b.n[2] - 1;
  for (int a = 0; a < (planar ? 2 : 3); ++a)
    for (int side = 0; side < 2; ++side) {
      if (side == 0 ? b.lo[a] == 0 : b.lo[a] + b.n[a] == dims[a]) continue;  // the scan's edge
      const int64_t fixed = side == 0 ? 0 : b.n[a] - 1;
      for (int64_t k = k0; k <= k1; ++k)
        for (int64_t j = 0; j < b.n[1]; ++j)
          for (int64_t i = 0; i < b.n[0]; ++i) {
            const Index3 ix{i, j, k};
            if (ix[a] == fixed) seed(b.at(i, j, k));
          }
    }
  while (!stack.empty()) {
    const int64_t o = stack.back();
    stack.pop_back();
    const int64_t i = o % b.n[0], j = (o / b.n[0]) % b.n[1], k = o / plane;
    if (i > 0) seed(o - 1);
    if (i + 1 < b.n[0]) seed(o + 1);
    if (j > 0) seed(o - b.n[0]);
    if (j + 1 < b.n[1]) seed(o + b.n[0]);
    if (!planar) {
      if (k > 0) seed(o - plane);
      if (k + 1 < b.n[2]) seed(o + plane);
    }
  }
  for (int64_t o = first; o < first + count; ++o)
    if (!reached[size_t(o - first)]) solid[size_t(o)] = 1;
}

// seen[o] = 1 where a voxel of `solid` lies behind o along direction d (at o - t d, t >= 1, inside
// the box). Each loop runs the way its axis's component of d points, so o - d comes before o.
void sweepBehind(const std::vector<uint8_t>& solid, const Box& b, const Index3& d, std::vector<uint8_t>& seen) {
  const int64_t step = d[0] + b.n[0] * (d[1] + b.n[1] * d[2]);
  auto range = [&](int a) { return d[a] < 0 ? std::pair<int64_t, int64_t>{b.n[a] - 1, -1} : std::pair<int64_t, int64_t>{0, 1}; };
  const auto [k0, dk] = range(2);
  const auto [j0, dj] = range(1);
  const auto [i0, di] = range(0);
  for (int64_t k = k0; k >= 0 && k < b.n[2]; k += dk)
    for (int64_t j = j0; j >= 0 && j < b.n[1]; j += dj)
      for (int64_t i = i0; i >= 0 && i < b.n[0]; i += di) {
        const int64_t o = b.at(i, j, k);
        const int64_t pi = i - d[0], pj = j - d[1], pk = k - d[2];
        const bool inside = pi >= 0 && pi < b.n[0] && pj >= 0 && pj < b.n[1] && pk >= 0 && pk < b.n[2];
        seen[size_t(o)] = inside && (solid[size_t(o - step)] || seen[size_t(o - step)]);
      }
}

// Fills the background voxels of `solid` with solid on both sides along at least 12 of the 13 lines
// through them. A closed cavity is surrounded along all 13; a cavity's voxel in line with a gap of its
// shell loses one line, a tube's its axis; a dent or fossa, open to a side, loses every line with a
// component that way (nine of the thirteen for an opening facing an axis).
void fillSurrounded(std::vector<uint8_t>& solid, const Box& b) {
  constexpr int kLines = 12;
  std::vector<Index3> directions;  // one direction of each line
  for (int64_t dz = 0; dz <= 1; ++dz)
    for (int64_t dy = -1; dy <= 1; ++dy)
      for (int64_t dx = -1; dx <= 1; ++dx)
        if (dz == 1 || dy > 0 || (dy == 0 && dx > 0)) directions.push_back({dx, dy, dz});
  std::vector<uint8_t> lines(solid.size(), 0), ahead(solid.size()), behind(solid.size());
  for (const Index3& d : directions) {
    sweepBehind(solid, b, d, behind);
    sweepBehind(solid, b, {-d[0], -d[1], -d[2]}, ahead);
    for (size_t o = 0; o < solid.size(); ++o) lines[o] += behind[o] && ahead[o];
  }
  for (size_t o = 0; o < solid.size(); ++o)
    if (!solid[o] && lines[o] >= kLines) solid[o] = 1;
}

// The wrap, the closing by a ball of wrapRadiusMm, and the cavities it encloses: surrounded voxels,
// then enclosed in 3D, then (optionally) in axial slices.
Status wrapAndFill(std::vector<uint8_t>& solid, const Box& b, const Geometry& g, const SolidifyParams& p, const TaskContext& ctx) {
  if (const double r = wrapRadiusMm(p, g.spacing); r > 0) image::closeMm(solid, b.n, g.spacing, r);
  if (ctx.cancelled()) return cancelledError();
  if (p.surroundFill) fillSurrounded(solid, b);
  if (ctx.cancelled()) return cancelledError();
  fillEnclosed(solid, b, g.dims, -1);
  if (p.sliceFill) parallelFor(0, b.n[2], [&](int64_t k) { fillEnclosed(solid, b, g.dims, k); });
  return ok();
}

// Calls f(neighbour offset) for the 26 neighbours of box offset o inside the box.
template <class F>
void forNeighbours(const Box& b, int64_t o, F f) {
  const int64_t i = o % b.n[0], j = (o / b.n[0]) % b.n[1], k = o / (b.n[0] * b.n[1]);
  for (int64_t dk = -1; dk <= 1; ++dk)
    for (int64_t dj = -1; dj <= 1; ++dj)
      for (int64_t di = -1; di <= 1; ++di) {
        if (!di && !dj && !dk) continue;
        const int64_t a = i + di, c = j + dj, e = k + dk;
        if (a >= 0 && a < b.n[0] && c >= 0 && c < b.n[1] && e >= 0 && e < b.n[2]) f(b.at(a, c, e));
      }
}

// The rim: background voxels with bright[o], reached from `bone` through such voxels (26-neighbours)
// in at most `steps` steps.
std::vector<uint8_t> rimOf(const std::vector<uint8_t>& bone, const std::vector<uint8_t>& bright, const Box& b, int64_t steps) {
  std::vector<uint8_t> rim(bone.size(), 0);
  std::vector<int64_t> front, next;
  for (int64_t o = 0; o < b.count(); ++o)
    if (bone[size_t(o)]) front.push_back(o);
  for (int64_t s = 0; s < steps && !front.empty(); ++s) {
    next.clear();
    for (int64_t o : front)
      forNeighbours(b, o, [&](int64_t q) {
        if (bright[size_t(q)] && !bone[size_t(q)] && !rim[size_t(q)]) {
          rim[size_t(q)] = 1;
          next.push_back(q);
        }
      });
    front.swap(next);
  }
  return rim;
}

// Adds to `whole` each cavity the rim closed (26-connected voxels of `withRim` in neither `whole` nor
// `rim`) with more of its faces against `whole` than against the rim and the background, and the rim
// voxels around it: a cavity of this bone. A neighbour's marrow the rim reached is bounded by its own
// cortex (the rim), a joint the wrap bridged as much by the neighbour as by the bone. The scan's edge
// counts as the bone's, as it closes cavities where the scan cuts the bone.
void addClosedByRim(std::vector<uint8_t>& whole, const std::vector<uint8_t>& withRim, const std::vector<uint8_t>& rim,
                    const Box& b, const Index3& dims) {
  std::vector<uint8_t> seen(whole.size(), 0);
  std::vector<int64_t> piece, stack, accepted;
  auto cavity = [&](int64_t o) { return withRim[size_t(o)] && !whole[size_t(o)] && !rim[size_t(o)]; };
  for (int64_t start = 0; start < b.count(); ++start) {
    if (!cavity(start) || seen[size_t(start)]) continue;
    piece.clear();
    stack.assign(1, start);
    seen[size_t(start)] = 1;
    int64_t boneFaces = 0, otherFaces = 0;
    while (!stack.empty()) {
      const int64_t o = stack.back();
      stack.pop_back();
      piece.push_back(o);
      forNeighbours(b, o, [&](int64_t q) {
        if (cavity(q) && !seen[size_t(q)]) {
          seen[size_t(q)] = 1;
          stack.push_back(q);
        }
      });
      const Index3 c{o % b.n[0], (o / b.n[0]) % b.n[1], o / (b.n[0] * b.n[1])};
      for (int a = 0; a < 3; ++a)
        for (int side : {-1, 1}) {
          Index3 nb = c;
          nb[a] += side;
          if (nb[a] < 0 || nb[a] >= b.n[a]) {
            const int64_t global = b.lo[a] + nb[a];
            (global < 0 || global >= dims[a] ? boneFaces : otherFaces) += 1;
            continue;
          }
          const int64_t q = b.at(nb[0], nb[1], nb[2]);
          if (whole[size_t(q)]) ++boneFaces;
          else if (!cavity(q)) ++otherFaces;
        }
    }
    if (boneFaces > otherFaces) accepted.insert(accepted.end(), piece.begin(), piece.end());
  }
  // Judged all before any is added: a piece's faces are those of the bone without the others.
  for (int64_t o : accepted) {
    whole[size_t(o)] = 1;
    forNeighbours(b, o, [&](int64_t q) {
      if (rim[size_t(q)]) whole[size_t(q)] = 1;
    });
  }
}

}  // namespace

RimTest brightIn(const image::ScanVolume& scan, const Index3& offset, double hu) {
  return [&scan, offset, hu](const Index3& at) {
    Index3 s;
    for (int a = 0; a < 3; ++a) {
      s[a] = at[a] + offset[a];
      if (s[a] < 0 || s[a] >= scan.geom.dims[a]) return false;
    }
    return scan.at(s[0], s[1], s[2]) >= hu;
  };
}

double wrapRadiusMm(const SolidifyParams& p, const Vec3& spacing) {
  if (p.closingMm <= 0) return 0.0;
  // Within the grids' tolerance of the floor closing_mm is kept (the ball holds voxels to it too).
  const double least = 2 * std::max({spacing[0], spacing[1], spacing[2]});
  return p.closingMm >= least - kGridToleranceMm ? p.closingMm : least;
}

Result<int64_t> solidify(image::LabelVolume& labels, uint8_t label, const SolidifyParams& p, const TaskContext& ctx,
                         const RimTest& bright) {
  if (label == 0) return badInput("solidify: label 0 is the background");
  if (!(p.closingMm >= 0) || !std::isfinite(p.closingMm)) return badInput("solidify: closing_mm must be a finite number >= 0");
  if (!(p.rimMm >= 0) || !std::isfinite(p.rimMm)) return badInput("solidify: rim_mm must be a finite number >= 0");
  if (!std::isfinite(p.rimHu)) return badInput("solidify: rim_hu must be a finite number");
  const Geometry& g = labels.geom;
  const image::Box found = image::boundsOf(labels, [label](uint8_t v) { return v == label; });
  if (found.holdsNothing()) return int64_t(0);
  const bool withRim = p.rimMm > 0 && bright;
  const double reach = wrapRadiusMm(p, g.spacing) + (withRim ? p.rimMm : 0);
  Index3 pad;
  for (int a = 0; a < 3; ++a) pad[a] = int64_t(std::ceil(reach / g.spacing[a])) + 1;
  const image::Box grown = found.grownWithin(pad, g.dims);
  const Box b{grown.lo, grown.size()};
  auto global = [&](int64_t o) {
    const int64_t i = o % b.n[0], j = (o / b.n[0]) % b.n[1], k = o / (b.n[0] * b.n[1]);
    return g.offset(b.lo[0] + i, b.lo[1] + j, b.lo[2] + k);
  };
  std::vector<uint8_t> bone(size_t(b.count()));
  for (int64_t o = 0; o < b.count(); ++o) bone[size_t(o)] = labels.data[size_t(global(o))] == label;
  std::vector<uint8_t> solid = bone;
  if (!withRim) {
    if (auto s = wrapAndFill(solid, b, g, p, ctx); !s) return s.error();
  } else {
    std::vector<uint8_t> rimmable(bone.size(), 0);  // bright background
    for (int64_t o = 0; o < b.count(); ++o) {
      const int64_t go = global(o);
      rimmable[size_t(o)] = labels.data[size_t(go)] == 0 &&
                            bright({go % g.dims[0], (go / g.dims[0]) % g.dims[1], go / (g.dims[0] * g.dims[1])});
    }
    const double finest = std::min({g.spacing[0], g.spacing[1], g.spacing[2]});
    const std::vector<uint8_t> rim = rimOf(bone, rimmable, b, int64_t(std::floor(p.rimMm / finest)));
    std::vector<uint8_t> closed = rim;
    for (size_t o = 0; o < closed.size(); ++o) closed[o] = closed[o] || bone[o];
    // The bone wrapped with and without its rim, side by side (each mostly serial sweeps).
    std::vector<Status> done(2, ok());
    parallelFor(0, 2, [&](int64_t w) { done[size_t(w)] = wrapAndFill(w ? closed : solid, b, g, p, ctx); });
    for (const Status& s : done)
      if (!s) return s.error();
    addClosedByRim(solid, closed, rim, b, g.dims);
  }
  // Written into background only, and never against another label.
  int64_t added = 0;
  for (int64_t o = 0; o < b.count(); ++o) {
    if (!solid[size_t(o)]) continue;
    const int64_t go = global(o);
    if (labels.data[size_t(go)] != 0) continue;
    const Index3 at{go % g.dims[0], (go / g.dims[0]) % g.dims[1], go / (g.dims[0] * g.dims[1])};
    if (image::anyFaceNeighbour(labels, at, [label](uint8_t v) { return v != 0 && v != label; })) continue;
    labels.data[size_t(go)] = label;
    ++added;
  }
  return added;
}

Result<int64_t> solidifyLabels(image::LabelVolume& labels, const SolidifyParams& p, const TaskContext& ctx,
                               const RimTest& bright) {
  auto chosen = labelsChosen(labels, p.labels, p.kStage);
  if (!chosen) return chosen.error();
  int64_t added = 0;
  for (uint8_t l : *chosen) {
    auto n = solidify(labels, l, p, ctx, bright);
    if (!n) return n.error();
    added += *n;
  }
  return added;
}

}  // namespace osteo::segmentation
