// NIfTI / NRRD / MHA round trips keep voxels and geometry; bad files are clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "TempDir.h"
#include "io/ImageFile.h"
#include "io/LabelMapFile.h"
#include "io/Scan.h"

using namespace osteo;

namespace {

Geometry obliqueGeometry() {
  Geometry g;
  g.dims = {7, 5, 4};
  g.spacing = {0.75, 0.8, 1.3};
  g.origin = {-12.5, 40.25, 101};
  const double c = std::cos(0.3), s = std::sin(0.3);
  g.direction = {{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
  return g;
}

}  // namespace

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, KeepsVoxelsOriginSpacingAndDirection) {
  test::TempDir dir;
  image::ScanVolume v(obliqueGeometry());
  for (size_t i = 0; i < v.data.size(); ++i) v.data[i] = int16_t(int(i) * 7 - 1024);
  const std::string path = dir.file("scan" + GetParam());
  ASSERT_TRUE(io::writeImage(v, path));
  auto back = io::readImage<int16_t>(path);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->data, v.data);
  EXPECT_TRUE(back->geom.sameGrid(v.geom, 1e-5));
  TaskContext ctx;
  auto scan = io::readScan(path, "", ctx);
  ASSERT_TRUE(scan) << scan.error().message;
  EXPECT_EQ(scan->volume.data, v.data);
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip, ::testing::Values(".nii", ".nii.gz", ".nrrd", ".mha"),
                         [](const auto& info) {
                           std::string n = info.param.substr(1);
                           std::replace(n.begin(), n.end(), '.', '_');
                           return n;
                         });

TEST(ImageFile, FloatVolumesRoundTrip) {
  test::TempDir dir;
  image::FloatVolume v(obliqueGeometry());
  for (size_t i = 0; i < v.data.size(); ++i) v.data[i] = float(i) * 0.25f - 3;
  ASSERT_TRUE(io::writeImage(v, dir.file("f.nrrd")));
  auto back = io::readImage<float>(dir.file("f.nrrd"));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->data, v.data);
}

TEST(ImageFile, ReadsAnalyzeHdrImg) {
  test::TempDir dir;
  image::ScanVolume v(obliqueGeometry());
  v.geom.direction = identity3();  // Analyze 7.5 has no orientation
  for (size_t i = 0; i < v.data.size(); ++i) v.data[i] = int16_t(i);
  // ITK's NIfTI IO writes Analyze 7.5 for .hdr names; writeImage only offers formats we keep geometry in.
  ASSERT_TRUE(io::writeImage(v, dir.file("a.nii")));
  // Turn the single-file NIfTI into an Analyze 7.5 .hdr/.img pair: the 348-byte header and the data.
  std::ifstream in(dir.file("a.nii"), std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
  std::vector<char> hdr(bytes.begin(), bytes.begin() + 348);
  std::memset(hdr.data() + 344, 0, 4);  // no NIfTI magic: an Analyze 7.5 header
  float voxOffset = 0;
  std::memcpy(hdr.data() + 108, &voxOffset, 4);
  std::ofstream(dir.file("a.hdr"), std::ios::binary).write(hdr.data(), 348);
  std::ofstream(dir.file("a.img"), std::ios::binary).write(bytes.data() + 352, std::streamsize(bytes.size() - 352));
  auto back = io::readImage<int16_t>(dir.file("a.hdr"));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->data, v.data);
  EXPECT_NEAR(back->geom.spacing[2], 1.3, 1e-6);
}

TEST(ImageFile, NanValuesAreRefused) {
  test::TempDir dir;
  image::FloatVolume v(obliqueGeometry(), 1.0f);
  v.data[5] = std::nanf("");
  ASSERT_TRUE(io::writeImage(v, dir.file("nan.mha")));  // ITK's NIfTI writer turns NaN into 0
  auto back = io::readImage<int16_t>(dir.file("nan.mha"));
  ASSERT_FALSE(back);
  EXPECT_NE(back.error().message.find("NaN"), std::string::npos);
}

TEST(ImageFile, OutOfRangeValuesAreRefusedForIntegerVolumes) {
  test::TempDir dir;
  image::FloatVolume v(obliqueGeometry(), 70000.0f);
  ASSERT_TRUE(io::writeImage(v, dir.file("big.mha")));
  EXPECT_FALSE(io::readImage<int16_t>(dir.file("big.mha")));
}

TEST(ImageFile, CorruptFileIsAClearErrorAndFailedWritesLeaveNoFile) {
  test::TempDir dir;
  std::ofstream(dir.file("bad.nii.gz")) << "garbage";
  auto r = io::readImage<int16_t>(dir.file("bad.nii.gz"));
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("bad.nii.gz"), std::string::npos);
  image::ScanVolume v(obliqueGeometry());
  EXPECT_FALSE(io::writeImage(v, dir.file("missing/sub/x.nii.gz")));
  EXPECT_FALSE(io::writeImage(v, dir.file("x.png")));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()) || std::filesystem::exists(dir.file("bad.nii.gz")));
  size_t files = 0;
  for (auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
}

// A map another tool wrote has no table of ours. A list of its values' names beside it (as the
// TotalSegmentator dataset ships clavicula_left = 1, ...) names them, so that no bone is called by
// what our own table numbers 1; without one, or beside a JSON of another kind, the bones' table.
TEST(LabelMapFile, AnotherToolsMapIsNamedByTheListBesideIt) {
  test::TempDir dir;
  image::LabelVolume l(obliqueGeometry());
  l.data[3] = 1;
  l.data[9] = 22;
  const std::string path = dir.file("bones.nii.gz");
  ASSERT_TRUE(io::writeImage(l, path));
  auto plain = io::readLabelMap(path);
  ASSERT_TRUE(plain) << plain.error().message;
  ASSERT_EQ(plain->table.labels.size(), 2u);
  EXPECT_EQ(plain->table.labels[0].name, "humerus");
  EXPECT_EQ(plain->table.labels[1].name, "label 22");
  std::ofstream(dir.file("bones.json")) << R"([{"value": 1, "name": "clavicula_left", "voxels": 3344},
                                              {"value": 22, "name": "rib_right_2", "voxels": 741},
                                              {"value": 7, "name": "skull", "voxels": 83989}])";
  auto named = io::readLabelMap(path);
  ASSERT_TRUE(named);
  ASSERT_EQ(named->table.labels.size(), 2u);  // the values the map holds
  EXPECT_EQ(named->table.labels[0].name, "clavicula_left");
  EXPECT_EQ(named->table.labels[1].name, "rib_right_2");
  EXPECT_EQ(named->table.labels[0].color, plain->table.labels[0].color);
  for (const char* other : {R"({"value": 1, "name": "x"})", R"([{"value": 300, "name": "x"}])", R"([{"value": 1}])", "not json"}) {
    std::ofstream(dir.file("bones.json")) << other;
    auto back = io::readLabelMap(path);
    ASSERT_TRUE(back) << other;
    EXPECT_EQ(back->table, plain->table) << other;
  }
}

TEST(LabelMapFile, KeepsNamesColoursAndSixteenBitFiles) {
  test::TempDir dir;
  io::LabelMap m;
  m.labels = image::LabelVolume(obliqueGeometry());
  m.labels.data[3] = 6;
  m.labels.data[9] = 7;
  m.table = segmentation::LabelTable::bones();
  for (int bits : {8, 16}) {
    const std::string path = dir.file("labels" + std::to_string(bits) + ".nii.gz");
    ASSERT_TRUE(io::writeLabelMap(m, path, bits));
    auto header = io::readImageHeader(path);
    ASSERT_TRUE(header);
    EXPECT_EQ(header->bits, bits);
    auto back = io::readLabelMap(path);
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->labels.data, m.labels.data);
    EXPECT_EQ(back->table, m.table);
  }
}
