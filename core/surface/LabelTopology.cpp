#include "surface/LabelTopology.h"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "base/ParamsJson.h"
#include "image/Crop.h"
#include "image/DistanceTransform.h"

namespace osteo::surface {
namespace {

// kFixed: another label, near one, outside the image or taken off; kPlug: a plug on trial.
enum : uint8_t { kFree = 0, kIn = 1, kFixed = 2, kPlug = 3 };

// The label's box and a margin, voxel states x-fastest; lo is the image index of its first voxel.
struct Grid {
  Index3 lo{0, 0, 0}, n{0, 0, 0};
  std::array<int64_t, 3> step{1, 0, 0};
  std::vector<uint8_t> s;
  // Per anchor, a bit for each mode of wellCompose: that mode has to look at its 2x2x2 cube (it
  // changed since, or adding found a configuration there it could not mend).
  std::vector<uint8_t> unseen;
  static constexpr uint8_t kAdd = 1, kCut = 2, kBothModes = kAdd | kCut;
  void changedAt(int64_t c) {
    for (int b = 0; b < 8; ++b)
      unseen[size_t(c - (b & 1) * step[0] - ((b >> 1) & 1) * step[1] - ((b >> 2) & 1) * step[2])] = kBothModes;
  }
  int64_t index(int64_t i, int64_t j, int64_t k) const { return i + step[1] * j + step[2] * k; }
  bool in(int64_t a) const { return s[size_t(a)] == kIn; }
  bool set(int64_t a, int64_t& count) {
    if (s[size_t(a)] != kFree) return false;
    s[size_t(a)] = kIn;
    ++count;
    return true;
  }
};

// Max filter of radius r along one axis, in place.
void dilateAxis(std::vector<uint8_t>& m, const Grid& g, int axis, int r) {
  std::vector<uint8_t> line(size_t(g.n[axis]));
  const int u = (axis + 1) % 3, w = (axis + 2) % 3;
  for (int64_t b = 0; b < g.n[w]; ++b)
    for (int64_t a = 0; a < g.n[u]; ++a) {
      const int64_t base = a * g.step[u] + b * g.step[w];
      for (int64_t x = 0; x < g.n[axis]; ++x) line[size_t(x)] = m[size_t(base + x * g.step[axis])];
      for (int64_t x = 0; x < g.n[axis]; ++x) {
        uint8_t any = 0;
        for (int64_t d = std::max<int64_t>(0, x - r); d <= std::min(g.n[axis] - 1, x + r) && !any; ++d) any = line[size_t(d)];
        m[size_t(base + x * g.step[axis])] = any;
      }
    }
}

Grid makeGrid(const image::LabelVolume& labels, uint8_t label, const image::Box& box, int margin, int keepAway) {
  Grid g;
  for (int a = 0; a < 3; ++a) {
    g.lo[a] = box.lo[a] - margin;
    g.n[a] = box.hi[a] - box.lo[a] + 1 + 2 * margin;
  }
  g.step = {1, g.n[0], g.n[0] * g.n[1]};
  g.s.assign(size_t(g.n[0] * g.n[1] * g.n[2]), kFree);
  g.unseen.assign(g.s.size(), Grid::kBothModes);
  std::vector<uint8_t> other(g.s.size(), 0);
  for (int64_t k = 0; k < g.n[2]; ++k)
    for (int64_t j = 0; j < g.n[1]; ++j)
      for (int64_t i = 0; i < g.n[0]; ++i) {
        const Index3 at{g.lo[0] + i, g.lo[1] + j, g.lo[2] + k};
        const size_t a = size_t(g.index(i, j, k));
        if (!labels.geom.contains(at)) {
          g.s[a] = kFixed;
          continue;
        }
        const uint8_t v = labels.at(at[0], at[1], at[2]);
        if (v == label) g.s[a] = kIn;
        else other[a] = v != 0;
      }
  for (int axis = 0; axis < 3; ++axis) dilateAxis(other, g, axis, keepAway);
  for (size_t a = 0; a < g.s.size(); ++a)
    if (g.s[a] == kFree && other[a]) g.s[a] = kFixed;
  return g;
}

// Makes the label well-composed: no two of its voxels touch only along an edge or at a corner, nor
// two background voxels (a 2x2 square with the label on the other diagonal; a 2x2x2 cube with the
// label all around an antipodal pair). Adding: a background voxel that may change joins the label
// (the pair is bridged). Taking off, for what adding could not mend (no free voxel there, beside
// another label): one voxel of the pair leaves it, the one with the fewest face neighbours in the
// label, and is never added back; each mode only adds or only takes off, so it ends.
// Every configuration lies in the 2x2x2 cube anchored at its lowest voxel, so a mode looks only at
// the anchors whose cube changed since it last looked at them (after the first pass, on a tibia a
// few of its box's four million): it mends what full passes would, in the same order.
int64_t wellCompose(Grid& g, bool adding, const TaskContext& ctx) {
  int64_t changed = 0;
  const auto& st = g.step;
  const uint8_t mode = adding ? Grid::kAdd : Grid::kCut;
  bool unmended = false;  // adding found a configuration without a free voxel
  auto faceNeighbours = [&](int64_t a) {
    int n = 0;
    for (int64_t d : {st[0], st[1], st[2]}) n += g.in(a - d) + g.in(a + d);
    return n;
  };
  // bg: the voxels of the configuration outside the label, fg: those in it.
  auto mend = [&](const int64_t* bg, int nbg, const int64_t* fg, int nfg) {
    if (adding) {
      for (int x = 0; x < nbg; ++x)
        if (g.set(bg[x], changed)) return g.changedAt(bg[x]);
      unmended = true;
      return;
    }
    int64_t off = fg[0];
    for (int x = 1; x < nfg; ++x)
      if (faceNeighbours(fg[x]) < faceNeighbours(off)) off = fg[x];
    g.s[size_t(off)] = kFixed;
    g.changedAt(off);
    ++changed;
  };
  static constexpr std::array<std::array<int, 2>, 3> kPlanes{{{0, 1}, {0, 2}, {1, 2}}};
  for (int pass = 0; pass < 64; ++pass) {
    const int64_t before = changed;
    // Anchors one voxel in from the grid's edge, so that every face neighbour counted exists (the
    // margin is background).
    for (int64_t k = 1; k + 2 < g.n[2]; ++k) {
      if (ctx.cancelled()) return changed;
      for (int64_t j = 1; j + 2 < g.n[1]; ++j)
        for (int64_t i = 1; i + 2 < g.n[0]; ++i) {
          const int64_t a = g.index(i, j, k);
          if (!(g.unseen[size_t(a)] & mode)) continue;
          g.unseen[size_t(a)] = 0;
          unmended = false;
          int64_t c[8];
          int count = 0;
          for (int b = 0; b < 8; ++b) {
            c[b] = a + (b & 1) * st[0] + ((b >> 1) & 1) * st[1] + ((b >> 2) & 1) * st[2];
            count += g.in(c[b]);
          }
          if (count == 0 || count == 8) continue;  // the squares below are faces of this cube
          for (const auto& [u, v] : kPlanes) {
            const int64_t p10 = a + st[u], p01 = a + st[v], p11 = a + st[u] + st[v];
            const bool i00 = g.in(a), i10 = g.in(p10), i01 = g.in(p01), i11 = g.in(p11);
            if (i00 && i11 && !i10 && !i01) {
              const int64_t bg[2]{p10, p01}, fg[2]{a, p11};
              mend(bg, 2, fg, 2);
            } else if (i10 && i01 && !i00 && !i11) {
              const int64_t bg[2]{a, p11}, fg[2]{p10, p01};
              mend(bg, 2, fg, 2);
            }
          }
          count = 0;
          for (int b = 0; b < 8; ++b) count += g.in(c[b]);  // the squares' mends may have changed it
          for (int b = 0; b < 4 && (count == 2 || count == 6); ++b) {
            const bool pair = g.in(c[b]) == (count == 2) && g.in(c[7 - b]) == (count == 2);
            if (!pair) continue;
            int64_t ends[2]{c[b], c[7 - b]}, rest[6];
            for (int o = 0, r = 0; o < 8; ++o)
              if (o != b && o != 7 - b) rest[r++] = c[o];
            if (count == 2) mend(rest, 6, ends, 2);
            else mend(ends, 2, rest, 6);
            break;
          }
          if (unmended) g.unseen[size_t(a)] |= Grid::kCut;
        }
    }
    if (changed == before) break;
  }
  return changed;
}

// How much adding the kPlug voxels (all inside [lo, hi] of the grid) raises the Euler characteristic
// of the label's voxels: V - E + F - C over the voxels, their face-adjacent pairs, the 2x2 squares
// and the 2x2x2 cubes, counting the elements that hold a plug voxel.
int64_t eulerGain(const Grid& g, const Index3& lo, const Index3& hi) {
  auto full = [&](int64_t a) { return g.s[size_t(a)] == kIn || g.s[size_t(a)] == kPlug; };
  const auto& st = g.step;
  int64_t gain = 0;
  for (int64_t k = std::max<int64_t>(0, lo[2] - 1); k <= hi[2]; ++k)
    for (int64_t j = std::max<int64_t>(0, lo[1] - 1); j <= hi[1]; ++j)
      for (int64_t i = std::max<int64_t>(0, lo[0] - 1); i <= hi[0]; ++i) {
        const int64_t a = g.index(i, j, k);
        const Index3 at{i, j, k};
        // Each element anchored at a: its corners are a plus a subset of the axis steps in `axes`.
        for (int axes = 0; axes < 8; ++axes) {
          bool fits = true;
          for (int d = 0; d < 3; ++d) fits &= !((axes >> d) & 1) || at[d] + 1 < g.n[d];
          if (!fits) continue;
          bool all = true, plug = false;
          for (int sub = 0; sub < 8 && all; ++sub) {
            if ((sub & axes) != sub) continue;
            const int64_t c = a + (sub & 1) * st[0] + ((sub >> 1) & 1) * st[1] + ((sub >> 2) & 1) * st[2];
            all = full(c);
            plug |= g.s[size_t(c)] == kPlug;
          }
          if (all && plug) gain += (__builtin_popcount(unsigned(axes)) % 2 == 0) ? 1 : -1;
        }
      }
  return gain;
}

// The background voxels a closing by a ball of radius r adds, in 26-connected pieces; each piece
// joins the label when it raises the Euler characteristic (plugs a tunnel).
void plug(Grid& g, int r, const TaskContext& ctx, TopologyReport& rep) {
  auto inside = [&](int64_t i, int64_t j, int64_t k) {
    return i >= 0 && j >= 0 && k >= 0 && i < g.n[0] && j < g.n[1] && k < g.n[2];
  };
  // The closing by a ball of r voxels; the candidates are the free voxels it adds.
  std::vector<uint8_t> candidate(g.s.size());
  for (size_t a = 0; a < g.s.size(); ++a) candidate[a] = g.s[a] == kIn;
  image::closeMm(candidate, g.n, {1, 1, 1}, r);
  if (ctx.cancelled()) return;
  for (size_t a = 0; a < g.s.size(); ++a) candidate[a] = candidate[a] && g.s[a] == kFree;
  std::vector<int64_t> piece, stack;
  for (int64_t start = 0; start < int64_t(candidate.size()); ++start) {
    if (!candidate[size_t(start)]) continue;
    if (ctx.cancelled()) return;
    piece.clear();
    stack = {start};
    candidate[size_t(start)] = 0;
    Index3 lo{g.n[0], g.n[1], g.n[2]}, hi{-1, -1, -1};
    while (!stack.empty()) {
      const int64_t a = stack.back();
      stack.pop_back();
      piece.push_back(a);
      const Index3 at{a % g.n[0], (a / g.n[0]) % g.n[1], a / (g.n[0] * g.n[1])};
      for (int d = 0; d < 3; ++d) {
        lo[d] = std::min(lo[d], at[d]);
        hi[d] = std::max(hi[d], at[d]);
      }
      for (int64_t z = -1; z <= 1; ++z)
        for (int64_t y = -1; y <= 1; ++y)
          for (int64_t x = -1; x <= 1; ++x) {
            if (!inside(at[0] + x, at[1] + y, at[2] + z)) continue;
            const int64_t b = g.index(at[0] + x, at[1] + y, at[2] + z);
            if (candidate[size_t(b)]) {
              candidate[size_t(b)] = 0;
              stack.push_back(b);
            }
          }
    }
    for (int64_t a : piece) g.s[size_t(a)] = kPlug;
    const int64_t gain = eulerGain(g, lo, hi);
    for (int64_t a : piece) g.s[size_t(a)] = gain > 0 ? kIn : kFree;
    if (gain > 0) {
      for (int64_t a : piece) g.changedAt(a);
      rep.pluggedVoxels += int64_t(piece.size());
      rep.pluggedTunnels += gain;
    }
  }
}

}  // namespace

Result<image::LabelVolume> labelForSurface(const image::LabelVolume& labels, int label, int keepAway,
                                           const TopologyParams& p, const TaskContext& ctx, TopologyReport* report) {
  if (auto s = osteo::validate(p); !s) return s.error();
  const uint8_t value = uint8_t(label);
  const image::Box box = image::boundsOf(labels, [value](uint8_t v) { return v == value; });
  if (box.holdsNothing()) return badInput("label " + std::to_string(label) + " is empty or absent from the label map");
  // Room for the closing's ball on both sides, the voxel a bridge adds and a voxel of background.
  const int margin = 2 * p.plugVoxels + 3;
  Grid g = makeGrid(labels, value, box, margin, keepAway);
  TopologyReport rep;
  auto compose = [&] {
    if (!p.bridge) return;
    rep.bridgedVoxels += wellCompose(g, true, ctx);
    rep.cutVoxels += wellCompose(g, false, ctx);
  };
  compose();
  if (p.plugVoxels > 0) {
    plug(g, p.plugVoxels, ctx, rep);
    compose();  // a plug may touch the label diagonally somewhere else
  }
  if (ctx.cancelled()) return cancelledError();
  image::Box out;
  for (int a = 0; a < 3; ++a) {
    out.lo[a] = std::max<int64_t>(0, g.lo[a]);
    out.hi[a] = std::min(labels.geom.dims[a] - 1, g.lo[a] + g.n[a] - 1);
  }
  image::LabelVolume mask(image::cropGeometry(labels.geom, out), 0);
  const Index3 n = out.size();
  for (int64_t k = 0; k < n[2]; ++k)
    for (int64_t j = 0; j < n[1]; ++j)
      for (int64_t i = 0; i < n[0]; ++i)
        if (g.in(g.index(out.lo[0] - g.lo[0] + i, out.lo[1] - g.lo[1] + j, out.lo[2] - g.lo[2] + k)))
          mask.at(i, j, k) = value;
  if (report) *report = rep;
  return mask;
}

}  // namespace osteo::surface
