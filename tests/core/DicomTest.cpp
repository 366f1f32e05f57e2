// DICOM series reading: ordering by position, rescale to HU, several series, bad files.
#include <gdcmAttribute.h>
#include <gdcmWriter.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "DicomFixtures.h"
#include "TempDir.h"
#include "io/Scan.h"

using namespace osteo;
namespace fs = std::filesystem;

namespace {

Result<io::Scan> read(const std::string& path, const std::string& uid = "") {
  TaskContext ctx;
  return io::readScan(path, uid, ctx);
}

int16_t hu(const io::Scan& s, int i, int j, int k) { return s.volume.at(i, j, k); }

}  // namespace

TEST(Dicom, SortsByPositionNotByFileName) {
  test::TempDir dir;
  auto spec = test::rampSeries(7, 1.5);
  // Names in an order unrelated to position: "b" sorts before "a..." files etc.
  const char* names[] = {"zz.dcm", "a.dcm", "m1.dcm", "IMG0003", "b.dcm", "0.dcm", "q.dcm"};
  for (int k = 0; k < 7; ++k) spec.slices[k].fileName = names[k];
  std::swap(spec.slices[1], spec.slices[5]);  // write order differs too
  test::writeDicomSeries(spec, dir.path().string());
  auto scan = read(dir.path().string());
  ASSERT_TRUE(scan) << scan.error().message;
  ASSERT_EQ(scan->volume.geom.dims, (Index3{10, 8, 7}));
  for (int k = 0; k < 7; ++k) EXPECT_EQ(hu(*scan, 3, 2, k), 100 * k - 500 + 3) << "slice " << k;
  EXPECT_EQ(scan->info.sliceFiles.front(), "zz.dcm");
  EXPECT_EQ(scan->info.sliceFiles.back(), "q.dcm");
  EXPECT_NEAR(scan->volume.geom.spacing[2], 1.5, 1e-9);
  EXPECT_NEAR(scan->volume.geom.spacing[0], 0.7, 1e-9);
  EXPECT_NEAR(scan->volume.geom.origin[2], 5.0, 1e-6);
  EXPECT_NEAR(scan->volume.geom.origin[0], -10.0, 1e-6);
  EXPECT_EQ(scan->info.modality, "CT");
  EXPECT_EQ(scan->info.kvp, 120);
  EXPECT_TRUE(scan->info.issues.empty());
}

TEST(Dicom, AppliesRescaleInterceptToHu) {
  test::TempDir dir;
  auto spec = test::rampSeries(3, 1.0);
  spec.intercept = -2000;
  test::writeDicomSeries(spec, dir.path().string());
  auto scan = read(dir.path().string());
  ASSERT_TRUE(scan) << scan.error().message;
  EXPECT_EQ(hu(*scan, 0, 0, 0), -500);
  EXPECT_EQ(scan->info.rescaleIntercept, -2000);
}

TEST(Dicom, FolderWithTwoSeriesListsThemAndReadsTheChosenOne) {
  test::TempDir dir;
  auto a = test::rampSeries(3, 1.0), b = test::rampSeries(4, 2.0);
  b.seriesUid = "1.2.826.0.1.3680043.2.1125.99.2";
  for (auto& s : b.slices) s.fileName = "b_" + s.fileName;
  test::writeDicomSeries(a, dir.path().string());
  test::writeDicomSeries(b, dir.path().string());
  auto list = io::listDicomSeries(dir.path().string());
  ASSERT_TRUE(list);
  ASSERT_EQ(list->size(), 2u);
  auto mixed = read(dir.path().string());
  ASSERT_FALSE(mixed);
  EXPECT_NE(mixed.error().message.find("pick one"), std::string::npos);
  EXPECT_NE(mixed.error().message.find(b.seriesUid), std::string::npos);
  auto chosen = read(dir.path().string(), b.seriesUid);
  ASSERT_TRUE(chosen) << chosen.error().message;
  EXPECT_EQ(chosen->volume.geom.dims[2], 4);
  EXPECT_NEAR(chosen->volume.geom.spacing[2], 2.0, 1e-9);
}

TEST(Dicom, ReadsASingleFile) {
  test::TempDir dir;
  test::writeDicomSeries(test::rampSeries(3, 1.0), dir.path().string());
  auto scan = read(dir.file("slice1.dcm"));
  ASSERT_TRUE(scan) << scan.error().message;
  EXPECT_EQ(scan->volume.geom.dims, (Index3{10, 8, 1}));
  EXPECT_EQ(hu(*scan, 0, 0, 0), -400);
}

TEST(Dicom, ReportsAGapByFileName) {
  test::TempDir dir;
  auto spec = test::rampSeries(6, 1.0);
  spec.slices.erase(spec.slices.begin() + 3);
  test::writeDicomSeries(spec, dir.path().string());
  auto scan = read(dir.path().string());
  ASSERT_TRUE(scan) << scan.error().message;
  ASSERT_EQ(scan->info.issues.size(), 1u);
  EXPECT_EQ(scan->info.issues[0].kind, io::SliceIssueKind::Gap);
  EXPECT_EQ(scan->info.issues[0].file, "slice4.dcm");
  EXPECT_NE(scan->info.issues[0].detail.find("slice2.dcm"), std::string::npos);
}

TEST(Dicom, ReportsNonUniformSpacing) {
  test::TempDir dir;
  auto spec = test::rampSeries(6, 1.0);
  spec.slices[4].position[2] += 0.2;
  test::writeDicomSeries(spec, dir.path().string());
  auto scan = read(dir.path().string());
  ASSERT_TRUE(scan) << scan.error().message;
  ASSERT_FALSE(scan->info.issues.empty());
  EXPECT_EQ(scan->info.issues[0].kind, io::SliceIssueKind::NonUniformSpacing);
  EXPECT_EQ(scan->info.issues[0].file, "slice4.dcm");
}

TEST(Dicom, TruncatedFileIsAClearError) {
  test::TempDir dir;
  test::writeDicomSeries(test::rampSeries(4, 1.0), dir.path().string());
  fs::resize_file(dir.file("slice2.dcm"), fs::file_size(dir.file("slice2.dcm")) - 60);
  auto scan = read(dir.path().string());
  ASSERT_FALSE(scan);
  EXPECT_NE(scan.error().message.find("slice2.dcm"), std::string::npos) << scan.error().message;
}

TEST(Dicom, NonImageFileInTheSeriesIsAClearError) {
  test::TempDir dir;
  auto spec = test::rampSeries(3, 1.0);
  test::writeDicomSeries(spec, dir.path().string());
  gdcm::Writer w;
  w.GetFile().GetHeader().SetDataSetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
  gdcm::DataSet& ds = w.GetFile().GetDataSet();
  gdcm::Attribute<0x0008, 0x0016> sop{"1.2.840.10008.5.1.4.1.1.88.11"};  // basic text SR
  gdcm::Attribute<0x0008, 0x0018> inst{"1.2.826.0.1.3680043.2.1125.99.77"};
  gdcm::Attribute<0x0020, 0x000e> series{spec.seriesUid.c_str()};
  ds.Replace(sop.GetAsDataElement());
  ds.Replace(inst.GetAsDataElement());
  ds.Replace(series.GetAsDataElement());
  w.SetFileName(dir.file("report.dcm").c_str());
  ASSERT_TRUE(w.Write());
  auto scan = read(dir.path().string());
  ASSERT_FALSE(scan);
  EXPECT_NE(scan.error().message.find("report.dcm"), std::string::npos) << scan.error().message;
}

TEST(Dicom, MixedSizesInOneSeriesAreRefused) {
  test::TempDir dir;
  auto a = test::rampSeries(3, 1.0);
  test::writeDicomSeries(a, dir.path().string());
  auto b = test::rampSeries(1, 1.0);
  b.rows = 4;
  b.slices[0].hu.resize(4 * 10);
  b.slices[0].position[2] = 50;
  b.slices[0].fileName = "odd.dcm";
  test::writeDicomSeries(b, dir.path().string());
  auto scan = read(dir.path().string());
  ASSERT_FALSE(scan);
  EXPECT_NE(scan.error().message.find("mixed series"), std::string::npos) << scan.error().message;
}

TEST(Dicom, MissingFolderAndEmptyFolderAreClearErrors) {
  auto missing = read("/nonexistent/osteo/scan");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no such file"), std::string::npos);
  test::TempDir dir;
  auto empty = read(dir.path().string());
  ASSERT_FALSE(empty);
}

TEST(Dicom, FolderWithoutDicomIsAClearError) {
  test::TempDir dir;
  std::ofstream(dir.file("notes.txt")) << "not an image";
  auto scan = read(dir.path().string());
  ASSERT_FALSE(scan);
  EXPECT_NE(scan.error().message.find("no DICOM"), std::string::npos);
}
