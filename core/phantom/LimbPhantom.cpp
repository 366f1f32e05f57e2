#include "phantom/LimbPhantom.h"

#include <cmath>
#include <numbers>
#include <random>

#include "base/Parallel.h"

namespace osteo::phantom {
namespace {

constexpr double kAir = -1000, kSkin = 40, kFat = -100, kMuscle = 50, kCortex = 1300, kMarrow = 20,
                 kCancellous = 350, kTable = 150;

struct BoneSection {
  double cx, cy, rx, ry, cortex;  // mm
};

// Cross-sections at height z (mm from the distal end); the proximal end (large z) flares.
BoneSection tibiaAt(double z, double length) {
  const double flare = 1.0 + 0.45 * std::exp(-(length - z) / 14.0);
  return {50 + 3 * std::sin(z / 40.0), 46, 13 * flare, 11 * flare, 3.0 / std::sqrt(flare)};
}
BoneSection fibulaAt(double z, double length) {
  const double flare = 1.0 + 0.35 * std::exp(-(length - z) / 10.0);
  return {86 - 2 * std::sin(z / 50.0), 56, 6 * flare, 5.5 * flare, 2.0};
}

// < 1 inside the ellipse of the section grown by `grow` mm.
double ellipse(const BoneSection& s, double x, double y, double grow) {
  const double dx = (x - s.cx) / (s.rx + grow), dy = (y - s.cy) / (s.ry + grow);
  return dx * dx + dy * dy;
}

// Box–Muller on a fixed engine: the same seed gives the same scan on every platform.
struct Noise {
  std::mt19937_64 rng;
  double next() {
    const double u1 = (double(rng() >> 11) + 0.5) * 0x1.0p-53, u2 = double(rng() >> 11) * 0x1.0p-53;
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
  }
};

// Seeds in the middle of the cortex, `perRing` around every `ringMm` of length (layout mm, scaled by fov).
std::vector<segmentation::Bubble> ringSeeds(BoneSection (*at)(double, double), const LimbPhantomParams& p,
                                            double length, double fov, int perRing, double ringMm, double radiusMm) {
  std::vector<segmentation::Bubble> out;
  std::vector<double> heights;
  for (double z = ringMm / 2; z < length - ringMm / 2; z += ringMm) heights.push_back(z);
  heights.push_back(length - 3);  // the flared end, where the shell is thinnest
  for (double z : heights) {
    const BoneSection s = at(z, length);
    for (int a = 0; a < perRing; ++a) {
      const double t = 2 * std::numbers::pi * a / perRing;
      const double x = s.cx + (s.rx - s.cortex / 2) * std::cos(t), y = s.cy + (s.ry - s.cortex / 2) * std::sin(t);
      out.push_back({{std::lround(x * fov / p.pixelMm), std::lround(y * fov / p.pixelMm), std::lround(z / p.sliceMm - 0.5)},
                     radiusMm});
    }
  }
  return out;
}

}  // namespace

LimbPhantom makeLimbPhantom(const LimbPhantomParams& p) {
  Geometry g;
  g.dims = {p.nx, p.ny, p.nz};
  g.spacing = {p.pixelMm, p.pixelMm, p.sliceMm};
  LimbPhantom out;
  out.scan = image::ScanVolume(g);
  out.truth = image::LabelVolume(g);
  out.vessel = image::LabelVolume(g);
  std::vector<float> hu(size_t(g.voxelCount()));
  const double length = double(p.nz) * p.sliceMm;
  const double fov = double(p.nx) * p.pixelMm / 128.0;  // layout is drawn for a 115 mm field of view
  parallelFor(0, p.nz, [&](int64_t k) {
    const double z = (double(k) + 0.5) * p.sliceMm;
    const BoneSection tib = tibiaAt(z, length), fib = fibulaAt(z, length);
    const double legRx = 46 - 6 * (1 - z / length), legRy = 38 - 4 * (1 - z / length);
    for (int64_t j = 0; j < p.ny; ++j)
      for (int64_t i = 0; i < p.nx; ++i) {
        const double x = (double(i) * p.pixelMm) / fov, y = (double(j) * p.pixelMm) / fov;
        const double lx = (x - 58) / legRx, ly = (y - 50) / legRy, leg = std::sqrt(lx * lx + ly * ly);
        const double depth = (1 - leg) * std::min(legRx, legRy);  // mm inside the skin surface, roughly
        double v = kAir;
        uint8_t label = 0;
        if (leg < 1) v = depth < 2 ? kSkin : depth < 8 ? kFat : kMuscle;
        for (const auto& [s, lab] : {std::pair{tib, kTibiaLabel}, std::pair{fib, kFibulaLabel}}) {
          if (ellipse(s, x, y, 0) < 1) {
            label = lab;
            const bool epiphysis = z > length - 25;
            v = ellipse(s, x, y, -s.cortex) < 1 ? (epiphysis ? kCancellous : kMarrow) : kCortex;
          }
        }
        if (y > 100 && y < 104 && x > 4 && x < 112) v = kTable;  // table plank under the leg
        // The artery runs in the muscle between tibia and skin, as bright as the cortex when
        // vesselHu says so: the case a threshold cannot tell from bone (issue 14's classifier).
        if (p.vesselHu > 0 && std::hypot(x - 38, y - 68) < 2.7) {
          v = p.vesselHu;
          out.vessel.at(i, j, k) = 1;
        }
        hu[g.offset(i, j, k)] = float(v);
        out.truth.at(i, j, k) = label;
      }
  });
  // Mild in-plane blur [1 2 1]/4 as a scanner point-spread function, then streaks and noise.
  std::vector<float> tmp(hu.size());
  for (int pass = 0; pass < 2; ++pass) {
    const int64_t stride = pass == 0 ? 1 : p.nx;
    parallelFor(0, p.nz, [&](int64_t k) {
      for (int64_t j = 0; j < p.ny; ++j)
        for (int64_t i = 0; i < p.nx; ++i) {
          const int64_t o = g.offset(i, j, k), c = pass == 0 ? i : j, n = pass == 0 ? p.nx : p.ny;
          const float a = hu[c > 0 ? o - stride : o], b = hu[c + 1 < n ? o + stride : o];
          tmp[o] = 0.25f * a + 0.5f * hu[o] + 0.25f * b;
        }
    });
    hu.swap(tmp);
  }
  Noise noise{std::mt19937_64(p.seed)};
  for (int64_t k = 0; k < p.nz; ++k) {
    const double z = (double(k) + 0.5) * p.sliceMm;
    const BoneSection tib = tibiaAt(z, length);
    const bool streak = p.streaks && k % 12 == 6;
    for (int64_t j = 0; j < p.ny; ++j)
      for (int64_t i = 0; i < p.nx; ++i) {
        double v = hu[g.offset(i, j, k)] + p.noiseHu * noise.next();
        if (streak) {
          const double dx = i * p.pixelMm / fov - tib.cx, dy = j * p.pixelMm / fov - tib.cy;
          const double r = std::sqrt(dx * dx + dy * dy), t = std::atan2(dy, dx);
          v += 120 * std::cos(9 * t) * std::exp(-r / 35.0);
        }
        out.scan.at(i, j, k) = int16_t(std::lround(std::clamp(v, -1024.0, 3071.0)));
      }
  }
  out.tibiaBubbles = ringSeeds(tibiaAt, p, length, fov, 6, 16, 1.5 * fov);
  out.fibulaBubbles = ringSeeds(fibulaAt, p, length, fov, 2, 16, 1.0 * fov);
  return out;
}

io::Scan phantomScan(const LimbPhantomParams& p) {
  io::Scan s;
  s.volume = makeLimbPhantom(p).scan;
  s.info = io::infoFromVolume(s.volume, "bundled phantom (lower leg, seed " + std::to_string(p.seed) + ")",
                              "procedural phantom", 16);
  s.info.modality = "CT";
  return s;
}

}  // namespace osteo::phantom
