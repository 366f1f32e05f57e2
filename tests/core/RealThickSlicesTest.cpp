// A protocol our scans were not taken with (label realdata): the vhf-knee's right leg as a clinical
// CT takes it, 0.75 mm pixels and 2.5 mm slices (each slice the mean of the 1 mm ones it spans). The
// same bubbles, placed at the same millimetres, must give the same bones as at 1 mm: every parameter
// that is a length is in mm, the snake's step follows the voxel size, and solidify's wrap spans two
// slices at least (at its 3 mm the metaphysis, whose thin oblique shell reads below the threshold
// over several mm in 2.5 mm slices, stayed hollow: the tibia 0.940 of its 1 mm volume). Skips,
// saying why, only when ../shared/data is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "ClicksInParts.h"
#include "RealData.h"
#include "TempDir.h"
#include "io/ImageFile.h"
#include "io/LabelMapFile.h"
#include "io/Scan.h"
#include "io/SliceCheck.h"

using namespace osteo;

namespace {

constexpr double kPixelMm = 0.75, kSliceMm = 2.5;
const Index3 kLo{80, 170, 0}, kHi{279, 369, 319};  // the right leg below the knee joint: tibia and fibula

// The scan's box [kLo, kHi] resampled: bilinear in the plane, each slice the mean of the 1 mm slices
// under its 2.5 mm (weighted by how much of each it covers).
image::ScanVolume thickSlices(const image::ScanVolume& mm) {
  const Vec3 s = mm.geom.spacing;
  Geometry g = mm.geom;
  g.spacing = {kPixelMm, kPixelMm, kSliceMm};
  for (int a = 0; a < 3; ++a) g.dims[a] = int64_t(std::floor(double(kHi[a] - kLo[a]) * s[a] / g.spacing[a])) + 1;
  for (int r = 0; r < 3; ++r) {
    g.origin[r] = mm.geom.origin[r];
    for (int a = 0; a < 3; ++a) g.origin[r] += mm.geom.direction[r][a] * double(kLo[a]) * s[a];
  }
  image::ScanVolume out(g);
  for (int64_t k = 0; k < g.dims[2]; ++k) {
    const double zc = double(kLo[2]) + double(k) * kSliceMm / s[2], half = 0.5 * kSliceMm / s[2];
    std::vector<std::pair<int64_t, double>> slab;  // 1 mm slice, weight
    for (int64_t z = int64_t(std::floor(zc - half)); z <= int64_t(std::ceil(zc + half)); ++z) {
      const double w = std::min(double(z) + 0.5, zc + half) - std::max(double(z) - 0.5, zc - half);
      if (w > 0 && z >= 0 && z < mm.geom.dims[2]) slab.push_back({z, w});
    }
    for (int64_t j = 0; j < g.dims[1]; ++j)
      for (int64_t i = 0; i < g.dims[0]; ++i) {
        const double x = double(kLo[0]) + double(i) * kPixelMm / s[0], y = double(kLo[1]) + double(j) * kPixelMm / s[1];
        const int64_t x0 = std::min<int64_t>(int64_t(x), mm.geom.dims[0] - 2), y0 = std::min<int64_t>(int64_t(y), mm.geom.dims[1] - 2);
        const double fx = x - double(x0), fy = y - double(y0);
        double sum = 0, weight = 0;
        for (const auto& [z, w] : slab) {
          const double v = (1 - fy) * ((1 - fx) * mm.at(x0, y0, z) + fx * mm.at(x0 + 1, y0, z)) +
                           fy * ((1 - fx) * mm.at(x0, y0 + 1, z) + fx * mm.at(x0 + 1, y0 + 1, z));
          sum += w * v;
          weight += w;
        }
        out.at(i, j, k) = int16_t(std::lround(sum / weight));
      }
  }
  return out;
}

// The thick-slice voxel index along axis a of 1 mm voxel index v (nearest).
int64_t thickIndex(int64_t v, int a) { return std::lround(double(v - kLo[a]) / (a < 2 ? kPixelMm : kSliceMm)); }

}  // namespace

TEST(VhfKneeThickSlices, TibiaAndFibulaComeOutAsAtOneMillimetre) {
  const std::string knee = test::kData + "/vhf-knee";
  REQUIRE_DATA(knee);
  test::TempDir dir;
  TaskContext ctx;
  auto scan = io::readScan(knee, "", ctx);
  ASSERT_TRUE(scan) << scan.error().message;
  ASSERT_TRUE(io::replaceSlices(scan->volume, io::defectiveSlices(scan->info)));
  ASSERT_TRUE(io::writeImage(thickSlices(scan->volume), dir.file("thick.nii.gz")));
  scan->volume = {};

  // The tibia along its shaft, the fibula along its own (as the whole-bone test seeds them).
  const std::vector<segmentation::Bubble> fine = {{{200, 282, 100}, 12, 6}, {{190, 277, 180}, 12, 6}, {{180, 270, 260}, 12, 6},
                                                  {{178, 313, 150}, 3, 7},  {{163, 309, 250}, 3, 7}};
  std::vector<segmentation::Bubble> thick = fine;
  for (auto& b : thick)
    for (int a = 0; a < 3; ++a) b.center[size_t(a)] = thickIndex(b.center[size_t(a)], a);
  const std::string roi = std::to_string(kLo[0]) + "," + std::to_string(kLo[1]) + "," + std::to_string(kLo[2]) + "," +
                          std::to_string(kHi[0]) + "," + std::to_string(kHi[1]) + "," + std::to_string(kHi[2]);
  auto a = test::runCommand(std::string(OSTEO_CLI) + " segment " + knee + " --preset tibia --replace-defective --roi " + roi +
                            " --iterations 1000 --trim-edges" + test::bubbleArgs(fine) + " --out " + dir.file("fine.nii.gz"));
  ASSERT_EQ(a.status, 0) << a.err;
  auto b = test::runCommand(std::string(OSTEO_CLI) + " segment " + dir.file("thick.nii.gz") + " --preset tibia --iterations 1000 --trim-edges" +
                            test::bubbleArgs(thick) + " --out " + dir.file("thick-labels.nii.gz"));
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(b.err.find("warning"), std::string::npos) << b.err;  // every bubble on bone, every label grown
  auto fineMap = io::readLabelMap(dir.file("fine.nii.gz"));
  auto thickMap = io::readLabelMap(dir.file("thick-labels.nii.gz"));
  ASSERT_TRUE(fineMap && thickMap);
  const auto& f = fineMap->labels;
  const auto& t = thickMap->labels;

  // Volumes and Dice on the 1 mm grid (each 1 mm voxel of the box takes the label of the thick-slice
  // voxel it lies in), where the 1 mm run is itself right: the tibia's whole box, the fibula's shaft
  // below slice 290 (at its head the tibia's front, nearer through the tibiofibular joint, takes most
  // of it at 1 mm; the thick-slice run has it whole).
  const auto near = [&t](int64_t v, int a) { return std::clamp<int64_t>(thickIndex(v, a), 0, t.geom.dims[a] - 1); };
  for (const auto& [label, top] : {std::pair{6, kHi[2]}, std::pair{7, int64_t(289)}}) {
    int64_t inFine = 0, inThick = 0, both = 0;
    for (int64_t k = kLo[2]; k <= top; ++k)
      for (int64_t j = kLo[1]; j <= kHi[1]; ++j)
        for (int64_t i = kLo[0]; i <= kHi[0]; ++i) {
          const bool a1 = f.at(i, j, k) == label;
          const bool b1 = t.at(near(i, 0), near(j, 1), near(k, 2)) == label;
          inFine += a1;
          inThick += b1;
          both += a1 && b1;
        }
    const double dice = 2.0 * double(both) / double(inFine + inThick), ratio = double(inThick) / double(inFine);
    std::printf("label %d (slices to %lld): %.1f cm^3 at 1 mm, %.1f cm^3 at 0.75 x 0.75 x 2.5 mm (ratio %.3f), Dice %.3f\n",
                label, (long long)top, double(inFine) / 1000, double(inThick) / 1000, ratio, dice);
    EXPECT_GT(ratio, 0.95) << label;
    EXPECT_LT(ratio, 1.05) << label;
    EXPECT_GE(dice, 0.9) << label;
  }
}
