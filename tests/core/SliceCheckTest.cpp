// Defective-slice detection and repair by interpolation on synthetic volumes.
#include <gtest/gtest.h>

#include <random>

#include "io/SliceCheck.h"

using namespace osteo;

namespace {

// A smooth "anatomy" that changes slowly along k, with noise.
io::Scan smoothScan() {
  io::Scan s;
  Geometry g;
  g.dims = {40, 40, 12};
  s.volume = image::ScanVolume(g);
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0, 8);
  for (int64_t k = 0; k < 12; ++k)
    for (int64_t j = 0; j < 40; ++j)
      for (int64_t i = 0; i < 40; ++i) {
        const double r2 = (i - 20.0) * (i - 20.0) + (j - 20.0 - 0.2 * k) * (j - 20.0 - 0.2 * k);
        s.volume.at(i, j, k) = int16_t((r2 < 150 ? 1000 : -500) + n(rng));
      }
  for (int k = 0; k < 12; ++k) s.info.sliceFiles.push_back("f" + std::to_string(k) + ".dcm");
  return s;
}

}  // namespace

TEST(SliceCheck, CleanVolumeHasNoFindings) {
  auto s = smoothScan();
  io::checkSlices(s);
  EXPECT_TRUE(s.info.issues.empty());
}

TEST(SliceCheck, ShiftedAndCutSliceIsReportedByFileNameOnly) {
  auto s = smoothScan();
  // Like vhf.316: the content shifted down by 9 rows and the bottom cut off.
  const int64_t k = 6, nx = 40;
  for (int64_t j = 39; j >= 0; --j)
    for (int64_t i = 0; i < nx; ++i) s.volume.at(i, j, k) = j >= 9 ? s.volume.at(i, j - 9, k) : int16_t(-1024);
  io::checkSlices(s);
  ASSERT_EQ(s.info.issues.size(), 1u);
  EXPECT_EQ(s.info.issues[0].kind, io::SliceIssueKind::Defective);
  EXPECT_EQ(s.info.issues[0].file, "f6.dcm");
  EXPECT_EQ(io::defectiveSlices(s.info), std::vector<int64_t>{6});
}

TEST(SliceCheck, DefectiveFirstSliceIsReported) {
  auto s = smoothScan();
  for (int64_t i = 0; i < 40 * 40; ++i) s.volume.data[i] = -1024;
  io::checkSlices(s);
  ASSERT_EQ(io::defectiveSlices(s.info), std::vector<int64_t>{0});
}

TEST(SliceCheck, ReplacementInterpolatesTheNeighbours) {
  Geometry g;
  g.dims = {3, 2, 5};
  image::ScanVolume v(g);
  for (int64_t k = 0; k < 5; ++k)
    for (int64_t i = 0; i < 6; ++i) v.data[k * 6 + i] = int16_t(k * 100 + i);
  v.at(1, 1, 2) = 9999;
  ASSERT_TRUE(io::replaceSlices(v, {2, 3}));
  // slice 2 and 3 from slices 1 and 4: 1/3 and 2/3 of the way
  EXPECT_EQ(v.at(1, 1, 2), 200 + 4);
  EXPECT_EQ(v.at(0, 0, 3), 300);
  EXPECT_FALSE(io::replaceSlices(v, {7}));
  ASSERT_TRUE(io::replaceSlices(v, {0}));
  EXPECT_EQ(v.at(2, 0, 0), 100 + 2);  // an end slice copies its only neighbour
}
