// Malformed input over every command, case by case, as a hurried user and a fuzzer make it: bad
// numbers and options, volume files whose headers lie, DICOM fields that are not usable numbers,
// recipes with wrong types or non-finite values. Each must end with exit status 2, one line on
// stderr naming the problem, and nothing written: no output, no temporary left behind.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

#include "DicomFixtures.h"
#include "TempDir.h"
#include "io/ImageFile.h"

using namespace osteo;
namespace fs = std::filesystem;

namespace {

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void writeBytes(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

template <class T>
void poke(std::string& bytes, size_t at, T v) {
  std::memcpy(bytes.data() + at, &v, sizeof v);
}

// A valid 12 x 10 x 8 int16 volume (written by ITK), its header then patched by the case.
std::string niftiWith(const test::TempDir& d, const std::function<void(std::string&)>& patch) {
  image::Volume<int16_t> v;
  v.geom.dims = {12, 10, 8};
  v.geom.spacing = {1, 1, 2};
  v.data.assign(size_t(v.geom.voxelCount()), 100);
  const std::string path = d.file("in.nii");
  EXPECT_TRUE(io::writeImage(v, path));
  std::string bytes = readBytes(path);
  patch(bytes);
  writeBytes(path, bytes);
  return path;
}

std::string textFile(const test::TempDir& d, const std::string& name, const std::string& text) {
  writeBytes(d.file(name), text);
  return d.file(name);
}

const std::string kMhaHeader =
    "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\nCompressedData = False\n";
std::string mha(const test::TempDir& d, const std::string& fields) {
  return textFile(d, "in.mha", kMhaHeader + fields + "ElementType = MET_SHORT\nElementDataFile = LOCAL\n" + std::string(480, '\0'));
}
std::string mhaGood() { return "DimSize = 4 4 4\nElementSpacing = 1 1 1\nOffset = 0 0 0\nTransformMatrix = 1 0 0 0 1 0 0 0 1\n"; }

std::string nrrd(const test::TempDir& d, const std::string& fields) {
  return textFile(d, "in.nrrd", "NRRD0004\ntype: short\ndimension: 3\nencoding: raw\nendian: little\n" + fields + "\n\n" +
                                    std::string(480, '\0'));
}

// A two-slice DICOM series with one element's value replaced (same length, padded with spaces).
std::string dicomWith(const test::TempDir& d, uint16_t group, uint16_t element, const std::string& value) {
  const std::string folder = d.file("series");
  test::writeDicomSeries(test::rampSeries(2, 1.0), folder);
  for (const auto& e : fs::directory_iterator(folder)) {
    std::string bytes = readBytes(e.path().string());
    const char tag[4] = {char(group & 0xff), char(group >> 8), char(element & 0xff), char(element >> 8)};
    const size_t at = bytes.find(std::string(tag, 4), 132);
    EXPECT_NE(at, std::string::npos);
    if (at == std::string::npos) continue;
    uint16_t len;
    std::memcpy(&len, bytes.data() + at + 6, 2);
    std::string v = value.substr(0, len);
    v.resize(len, ' ');
    bytes.replace(at + 8, len, v);
    writeBytes(e.path().string(), bytes);
  }
  return folder;
}

struct Case {
  const char* name;
  // Makes the case's files in the folder; returns the arguments ({out} for the output).
  std::function<std::string(const test::TempDir&)> make;
  const char* needle;  // part of the one stderr line
};

// A 24 x 24 x 16 volume holding `value` in a box around its axis, over slices k0..k1-1.
template <class T>
std::string boxVolume(const test::TempDir& d, const std::string& name, T value, int64_t k0, int64_t k1) {
  image::Volume<T> v;
  v.geom.dims = {24, 24, 16};
  v.data.assign(size_t(v.geom.voxelCount()), 0);
  for (int64_t k = k0; k < k1; ++k)
    for (int64_t j = 8; j < 16; ++j)
      for (int64_t i = 8; i < 16; ++i) v.at(i, j, k) = value;
  EXPECT_TRUE(io::writeImage(v, d.file(name)));
  return d.file(name);
}
std::string phantomScan(const test::TempDir& d) { return boxVolume<int16_t>(d, "scan.nii.gz", 1200, 0, 16); }
std::string labels(const test::TempDir& d) { return boxVolume<uint8_t>(d, "labels.nii.gz", 6, 2, 14); }
std::string seg(const test::TempDir& d, const std::string& extra) {
  return "segment " + phantomScan(d) + " --out {out}.nii.gz --bubble 12,12,8,2 " + extra;
}
// A one-row manifest of the box scan and an empty recipe, given to batch.
std::string batch(const test::TempDir& d, const std::string& extra) {
  textFile(d, "m.csv", "id,scan\na," + phantomScan(d) + "\n");
  textFile(d, "r.json", R"({"format": "osteomesh-recipe", "version": 1, "stages": []})");
  return "batch " + d.file("m.csv") + " --recipe " + d.file("r.json") + " --out {out} " + extra;
}
std::string mesh(const test::TempDir& d, const std::string& extra) {
  return "mesh " + labels(d) + " --out {out} --label 6 " + extra;
}

const std::vector<Case> kCases = {
    // Numbers and options of segment.
    {"iterations_text", [](auto& d) { return seg(d, "--iterations abc"); }, "--iterations"},
    {"iterations_trailing", [](auto& d) { return seg(d, "--iterations 12x"); }, "--iterations"},
    {"iterations_negative", [](auto& d) { return seg(d, "--iterations -5"); }, "--iterations"},
    {"iterations_huge", [](auto& d) { return seg(d, "--iterations 99999999999999"); }, "--iterations"},
    {"iterations_fraction", [](auto& d) { return seg(d, "--iterations 2.5"); }, "--iterations"},
    {"bubble_three_numbers", [](auto& d) { return seg(d, "--bubble 1,2,3"); }, "--bubble"},
    {"bubble_text", [](auto& d) { return seg(d, "--bubble a,b,c,4"); }, "--bubble"},
    {"bubble_radius_inf", [](auto& d) { return seg(d, "--bubble 10,10,10,inf"); }, "finite"},
    {"bubble_radius_nan", [](auto& d) { return seg(d, "--bubble 10,10,10,nan"); }, "finite"},
    {"bubble_radius_zero", [](auto& d) { return seg(d, "--bubble 10,10,10,0"); }, "radius"},
    {"bubble_index_fraction", [](auto& d) { return seg(d, "--bubble 10.5,10,10,2"); }, "voxel index"},
    {"bubble_index_huge", [](auto& d) { return seg(d, "--bubble 1e300,10,10,2"); }, "voxel index"},
    {"bubble_empty_field", [](auto& d) { return seg(d, "--bubble 10,,10,2"); }, "not a number"},
    {"roi_five_numbers", [](auto& d) { return seg(d, "--roi 0,0,0,10,10"); }, "--roi"},
    {"roi_huge", [](auto& d) { return seg(d, "--roi 0,0,0,10,10,1e20"); }, "voxel index"},
    {"lower_nan", [](auto& d) { return seg(d, "--lower nan"); }, "finite"},
    {"lower_text", [](auto& d) { return seg(d, "--lower abc"); }, "--lower"},
    {"upper_inf", [](auto& d) { return seg(d, "--upper inf"); }, "finite"},
    {"upper_hex", [](auto& d) { return seg(d, "--upper 0x10"); }, "--upper"},
    {"smoothness_nan", [](auto& d) { return seg(d, "--smoothness nan"); }, "finite"},
    {"smoothness_blank", [](auto& d) { return seg(d, "--smoothness ' 3'"); }, "--smoothness"},
    {"label_text", [](auto& d) { return seg(d, "--label abc"); }, "--label"},
    {"label_256", [](auto& d) { return seg(d, "--label 256"); }, "--label"},
    {"label_zero", [](auto& d) { return seg(d, "--label 0"); }, "--label"},
    {"bits_12", [](auto& d) { return seg(d, "--bits 12"); }, "--bits"},
    {"bits_text", [](auto& d) { return seg(d, "--bits abc"); }, "--bits"},
    {"truth_label_text", [](auto& d) { return seg(d, "--truth " + labels(d) + " --truth-label abc"); }, "--truth-label"},
    {"truth_label_300", [](auto& d) { return seg(d, "--truth " + labels(d) + " --truth-label 300"); }, "--truth-label"},
    {"truth_missing", [](auto& d) { return seg(d, "--truth " + d.file("none.nii.gz")); }, "no such file"},
    {"report_folder_missing", [](auto& d) { return seg(d, "--report " + d.file("no/such/r.json")); }, "does not exist"},
    // All or nothing: the label map, report and recipe are committed together, so a report that cannot
    // be put in place (a folder of its name) leaves no label map either; a mesh run leaves no export.
    {"report_is_a_folder",
     [](auto& d) {
       fs::create_directory(d.file("r.json"));
       return seg(d, "--report " + d.file("r.json"));
     },
     "a folder of that name exists"},
    {"mesh_report_is_a_folder",
     [](auto& d) {
       fs::create_directory(d.file("r.json"));
       return mesh(d, "--no-tets --formats stl,ply --report " + d.file("r.json"));
     },
     "a folder of that name exists"},
    {"phantom_recipe_is_a_folder",
     [](auto& d) {
       fs::create_directories(d.file("ph/phantom-recipe.json"));
       return "phantom --out " + d.file("ph") + " --size 32,32,32";
     },
     "a folder of that name exists"},
    {"save_recipe_folder_missing", [](auto& d) { return seg(d, "--save-recipe " + d.file("no/r.json")); }, "does not exist"},
    {"out_folder_missing", [](auto& d) { return "segment " + phantomScan(d) + " --out " + d.file("no/l.nii.gz") + " --bubble 12,12,8,2"; },
     "does not exist"},
    {"unknown_option", [](auto& d) { return seg(d, "--iteration 5"); }, "unknown option"},
    // Cohorts given to batch.
    {"batch_no_manifest", [](auto& d) { return "batch " + d.file("none.csv") + " --recipe " + d.file("r.json") + " --out {out}"; },
     "cannot read the manifest"},
    {"batch_manifest_without_id",
     [](auto& d) {
       textFile(d, "m.csv", "scan\nx.nii.gz\n");
       return "batch " + d.file("m.csv") + " --recipe " + d.file("r.json") + " --out {out}";
     },
     "id and scan"},
    {"batch_recipe_missing",
     [](auto& d) {
       textFile(d, "m.csv", "id,scan\na," + phantomScan(d) + "\n");
       return "batch " + d.file("m.csv") + " --recipe " + d.file("none.json") + " --out {out}";
     },
     "cannot open recipe"},
    {"batch_row_zero", [](auto& d) { return batch(d, "--row 0"); }, "--row must be 1..1"},
    {"batch_emit_pbs", [](auto& d) { return batch(d, "--emit pbs"); }, "--emit takes slurm"},
    // Projects given to replay.
    {"replay_no_project", [](auto& d) { return "replay " + d.file("none.osteo") + " --out {out}"; }, "no project"},
    {"replay_formats_without_mesh",
     [](auto& d) {
       fs::create_directories(d.file("p.osteo"));
       textFile(d, "p.osteo/project.json", R"({"format": "osteomesh-project", "scan": "phantom"})");
       return "replay " + d.file("p.osteo") + " --out {out} --formats inp";
     },
     "--formats needs --mesh"},
    {"replay_edit_beyond_the_scan",
     [](auto& d) {
       fs::create_directories(d.file("p.osteo"));
       textFile(d, "p.osteo/project.json",
                R"({"format": "osteomesh-project", "scan": "phantom", "edits": [{"op": "crop", "box": [0, 0, 0, 500, 10, 10]}]})");
       return "replay " + d.file("p.osteo") + " --out {out}";
     },
     "edit 1 (crop) does not apply"},
    {"replay_bits_12",
     [](auto& d) {
       fs::create_directories(d.file("p.osteo"));
       textFile(d, "p.osteo/project.json", R"({"format": "osteomesh-project", "scan": "phantom"})");
       return "replay " + d.file("p.osteo") + " --out {out} --bits 12";
     },
     "--bits must be 8 or 16"},
    {"replay_scan_missing",
     [](auto& d) {
       fs::create_directories(d.file("p.osteo"));
       textFile(d, "p.osteo/project.json", R"({"format": "osteomesh-project", "scan": ")" + d.file("gone.nii.gz") + R"("})");
       return "replay " + d.file("p.osteo") + " --out {out}";
     },
     "gone.nii.gz"},
    {"set_without_value", [](auto& d) { return seg(d, "--set aniso.iterations"); }, "STAGE.FIELD=VALUE"},
    {"set_unknown_stage", [](auto& d) { return seg(d, "--set sharpen.amount=2"); }, "no sharpen stage"},
    {"set_misspelt_field", [](auto& d) { return seg(d, "--set aniso.iteration=2"); }, "unknown parameter 'iteration'"},
    {"set_out_of_range", [](auto& d) { return mesh(d, "--set tetgen.size_mm=-2"); }, "size_mm"},
    {"solidify_closing_nan", [](auto& d) { return seg(d, "--solidify --set solidify.closing_mm=nan"); }, "closing_mm"},
    {"solidify_closing_absurd", [](auto& d) { return seg(d, "--solidify --set solidify.closing_mm=1e9"); }, "closing_mm"},
    {"solidify_rim_nan", [](auto& d) { return seg(d, "--solidify --set solidify.rim_mm=nan"); }, "rim_mm"},
    {"solidify_rim_hu_word", [](auto& d) { return seg(d, "--solidify --set solidify.rim_hu=bone"); }, "rim_hu"},
    {"auto_bubbles_none_allowed", [](auto& d) { return seg(d, "--auto-bubbles --set suggest_bubbles.max_bubbles=0"); }, "max_bubbles"},
    {"auto_bubbles_volume_inf", [](auto& d) { return seg(d, "--auto-bubbles --set suggest_bubbles.min_volume_mm3=inf"); },
     "min_volume_mm3"},
    {"auto_bubbles_neck_nan", [](auto& d) { return seg(d, "--auto-bubbles --set suggest_bubbles.neck_ratio=nan"); }, "neck_ratio"},
    {"auto_bubbles_wrap_negative", [](auto& d) { return seg(d, "--auto-bubbles --set suggest_bubbles.wrap_mm=-1"); }, "wrap_mm"},
    {"auto_bubbles_cavity_huge", [](auto& d) { return seg(d, "--auto-bubbles --set suggest_bubbles.cavity_mm=1e9"); }, "cavity_mm"},
    {"auto_bubbles_each_label_number", [](auto& d) { return seg(d, "--auto-bubbles --set suggest_bubbles.each_label=3"); },
     "each_label"},
    {"auto_bubbles_piece_ratio_nan", [](auto& d) { return seg(d, "--auto-bubbles --set suggest_bubbles.piece_ratio=nan"); },
     "piece_ratio"},
    {"bubble_label_zero", [](auto& d) { return seg(d, "--bubble 12,12,8,2,0"); }, "--bubble label"},
    {"bubble_label_256", [](auto& d) { return seg(d, "--bubble 12,12,8,2,256"); }, "--bubble label"},
    {"bubble_six_numbers", [](auto& d) { return seg(d, "--bubble 12,12,8,2,6,7"); }, "i,j,k,radius_mm,label"},
    {"trim_edges_fraction_nan", [](auto& d) { return seg(d, "--trim-edges --set trim_edges.fraction=nan"); }, "fraction"},
    {"trim_edges_scale_unknown", [](auto& d) { return seg(d, "--trim-edges --set trim_edges.scale=median"); }, "scale"},
    {"split_joints_band_nan", [](auto& d) { return seg(d, "--split-joints --set split_joints.band_mm=nan"); }, "band_mm"},
    {"strokes_missing", [](auto& d) { return seg(d, "--strokes " + d.file("none.nii.gz")); }, "none.nii.gz"},
    {"strokes_of_one_class", [](auto& d) { return seg(d, "--strokes " + labels(d)); }, "both bone (1) and not bone (2)"},
    {"classify_model_broken",
     [](auto& d) {
       textFile(d, "r.json",
                R"({"format": "osteomesh-recipe", "version": 1, "stages": [{"stage": "classify", "params": {"model": [[0, 1.0, 0, 0.5]]}},
                    {"stage": "region_competition", "params": {}}]})");
       return "segment " + phantomScan(d) + " --out {out}.nii.gz --bubble 12,12,8,2 --recipe " + d.file("r.json");
     },
     "points outside its tree"},
    {"option_twice", [](auto& d) { return seg(d, "--lower 100 --lower 200"); }, "twice"},
    {"option_without_value", [](auto& d) { return seg(d, "--lower"); }, "needs a value"},
    {"preset_unknown", [](auto& d) { return seg(d, "--preset skullx"); }, "skullx"},
    {"preset_and_recipe", [](auto& d) { return seg(d, "--preset tibia --recipe x.json"); }, "not both"},
    {"recipe_missing", [](auto& d) { return seg(d, "--recipe " + d.file("none.json")); }, "none.json"},
    // Numbers and options of mesh.
    {"tet_size_text", [](auto& d) { return mesh(d, "--tet-size abc"); }, "--tet-size"},
    {"tet_size_nan", [](auto& d) { return mesh(d, "--tet-size nan"); }, "finite"},
    {"tet_size_negative", [](auto& d) { return mesh(d, "--tet-size -1"); }, "size_mm"},
    {"tet_size_tiny", [](auto& d) { return mesh(d, "--tet-size 1e-9"); }, "elements"},
    {"quality_nan", [](auto& d) { return mesh(d, "--quality nan"); }, "finite"},
    {"quality_text", [](auto& d) { return mesh(d, "--quality q"); }, "--quality"},
    {"mesh_label_text", [](auto& d) { return "mesh " + labels(d) + " --out {out} --label abc"; }, "--label"},
    {"mesh_label_empty_item", [](auto& d) { return "mesh " + labels(d) + " --out {out} --label 6,,7"; }, "--label"},
    {"mesh_label_300", [](auto& d) { return "mesh " + labels(d) + " --out {out} --label 300"; }, "--label"},
    {"mesh_label_absent", [](auto& d) { return "mesh " + labels(d) + " --out {out} --label 9"; }, "9"},
    {"formats_bogus_after_stl", [](auto& d) { return mesh(d, "--formats stl,bogus"); }, "bogus"},
    {"formats_inp_without_tets", [](auto& d) { return mesh(d, "--no-tets --formats inp"); }, "volume mesh"},
    {"surface_bogus", [](auto& d) { return mesh(d, "--surface fancy"); }, "--surface"},
    {"materials_bogus", [](auto& d) { return mesh(d, "--materials wood"); }, "--materials"},
    {"label_and_all_labels", [](auto& d) { return mesh(d, "--all-labels"); }, "not both"},
    {"mesh_without_out", [](auto& d) { return "mesh " + labels(d) + " --label 6"; }, "--out"},
    // dice, phantom, info, convert and the command line itself.
    {"dice_label_text", [](auto& d) { return "dice " + labels(d) + " " + labels(d) + " --label abc"; }, "--label"},
    {"dice_label_256", [](auto& d) { return "dice " + labels(d) + " " + labels(d) + " --label 256"; }, "--label"},
    {"dice_label_b_zero", [](auto& d) { return "dice " + labels(d) + " " + labels(d) + " --label-b 0"; }, "--label-b"},
    {"phantom_seed_text", [](auto&) { return std::string("phantom --out {out} --seed abc"); }, "--seed"},
    {"phantom_seed_negative", [](auto&) { return std::string("phantom --out {out} --seed -1"); }, "--seed"},
    {"phantom_size_two", [](auto&) { return std::string("phantom --out {out} --size 40,40"); }, "--size"},
    {"phantom_size_huge", [](auto&) { return std::string("phantom --out {out} --size 1e10,40,40"); }, "--size"},
    {"unknown_command", [](auto&) { return std::string("segmnet x"); }, "unknown command"},
    {"info_missing", [](auto& d) { return "info " + d.file("none.nii"); }, "no such file"},
    {"info_fifo", [](auto& d) { mkfifo(d.file("pipe").c_str(), 0600); return "info " + d.file("pipe"); }, "not a regular file"},
    {"info_fifo_nii", [](auto& d) { mkfifo(d.file("pipe.nii").c_str(), 0600); return "info " + d.file("pipe.nii"); }, "not a regular file"},
    {"info_empty_folder", [](auto& d) { fs::create_directory(d.file("empty")); return "info " + d.file("empty"); }, "empty"},
    // NIfTI headers that lie (the fields ITK trusts; a NaN sform would abort inside ITK).
    {"nifti_sform_nan", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { poke<int16_t>(b, 254, 2); poke<float>(b, 280, NAN); }); }, "sform"},
    {"nifti_qform_nan", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { poke<int16_t>(b, 252, 1); poke<float>(b, 256, NAN); }); }, "qform"},
    {"nifti_spacing_zero", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { poke<float>(b, 80, 0.0f); }); }, "spacing"},
    {"nifti_spacing_negative", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { poke<float>(b, 84, -1.0f); }); }, "spacing"},
    {"nifti_spacing_nan", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { poke<float>(b, 88, NAN); }); }, "spacing"},
    {"nifti_dims_huge", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { for (int a = 1; a <= 3; ++a) poke<int16_t>(b, 40 + 2 * a, 30000); }); }, "claims"},
    {"nifti_dim_zero", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { poke<int16_t>(b, 42, 0); }); }, "dimension"},
    {"nifti_dim0_bad", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { poke<int16_t>(b, 40, 9); }); }, "dim[0]"},
    {"nifti_vox_offset_past_end", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { poke<float>(b, 108, 1e6f); }); }, "claims"},
    {"nifti_vox_offset_nan", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { poke<float>(b, 108, NAN); }); }, "vox_offset"},
    {"nifti_slope_nan", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { poke<float>(b, 112, NAN); }); }, "scl_slope"},
    {"nifti_bitpix_bad", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { poke<int16_t>(b, 72, 3); }); }, "bitpix"},
    {"nifti_truncated", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { b.resize(b.size() / 2); }); }, "claims"},
    {"nifti_header_short", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { b.resize(200); }); }, "header"},
    {"nifti_not_nifti", [](auto& d) { return "info " + niftiWith(d, [](std::string& b) { poke<int32_t>(b, 0, 1234); }); }, "NIfTI"},
    {"nifti_gz_truncated",
     [](auto& d) {
       image::Volume<int16_t> v;
       v.geom.dims = {40, 40, 40};
       v.data.assign(size_t(v.geom.voxelCount()), 7);
       for (size_t i = 0; i < v.data.size(); ++i) v.data[i] = int16_t(i * 7919 % 3000);
       EXPECT_TRUE(io::writeImage(v, d.file("in.nii.gz")));
       std::string b = readBytes(d.file("in.nii.gz"));
       writeBytes(d.file("in.nii.gz"), b.substr(0, b.size() * 2 / 3));
       return "info " + d.file("in.nii.gz");
     },
     "in.nii.gz"},
    {"nifti_gz_garbage", [](auto& d) { return "info " + textFile(d, "in.nii.gz", std::string("\x1f\x8b garbage", 10)); }, "in.nii.gz"},
    // MetaImage and NRRD headers that lie.
    {"mha_dims_huge", [](auto& d) { return "info " + mha(d, "DimSize = 30000 30000 30000\nElementSpacing = 1 1 1\n"); }, "claims"},
    {"mha_spacing_zero", [](auto& d) { return "info " + mha(d, "DimSize = 4 4 4\nElementSpacing = 0 1 1\n"); }, "spacing"},
    {"mha_spacing_negative", [](auto& d) { return "info " + mha(d, "DimSize = 4 4 4\nElementSpacing = 1 -1 1\n"); }, "spacing"},
    {"mha_spacing_nan", [](auto& d) { return "info " + mha(d, "DimSize = 4 4 4\nElementSpacing = nan 1 1\n"); }, "in.mha"},
    {"mha_origin_nan", [](auto& d) { return "info " + mha(d, "DimSize = 4 4 4\nElementSpacing = 1 1 1\nOffset = nan 0 0\n"); }, "in.mha"},
    {"mha_direction_skew", [](auto& d) { return "info " + mha(d, "DimSize = 4 4 4\nElementSpacing = 1 1 1\nTransformMatrix = 1 0 0 1 1 0 0 0 1\n"); }, "in.mha"},
    {"mha_truncated", [](auto& d) { return "info " + mha(d, "DimSize = 16 16 16\nElementSpacing = 1 1 1\n"); }, "claims"},
    {"nrrd_sizes_huge", [](auto& d) { return "info " + nrrd(d, "sizes: 30000 30000 30000\nspacings: 1 1 1"); }, "claims"},
    {"nrrd_spacing_nan", [](auto& d) { return "info " + nrrd(d, "sizes: 4 4 4\nspacings: nan 1 1"); }, "in.nrrd"},
    {"nrrd_spacing_zero", [](auto& d) { return "info " + nrrd(d, "sizes: 4 4 4\nspacings: 0 1 1"); }, "in.nrrd"},
    {"nrrd_truncated", [](auto& d) { return "info " + nrrd(d, "sizes: 16 16 16\nspacings: 1 1 1"); }, "claims"},
    // DICOM fields that are not usable numbers.
    {"dicom_rows_65535", [](auto& d) {
       const std::string folder = d.file("series");
       test::writeDicomSeries(test::rampSeries(2, 1.0), folder);
       for (const auto& e : fs::directory_iterator(folder)) {
         std::string b = readBytes(e.path().string());
         for (uint16_t el : {uint16_t(0x0010), uint16_t(0x0011)}) {
           const char tag[4] = {0x28, 0x00, char(el), 0x00};
           const size_t at = b.find(std::string(tag, 4), 132);
           if (at != std::string::npos) poke<uint16_t>(b, at + 8, 65535);
         }
         writeBytes(e.path().string(), b);
       }
       return "info " + folder; }, "truncated"},
    {"dicom_pixel_spacing_text", [](auto& d) { return "info " + dicomWith(d, 0x0028, 0x0030, "abc\\abc"); }, "PixelSpacing"},
    {"dicom_pixel_spacing_zero", [](auto& d) { return "info " + dicomWith(d, 0x0028, 0x0030, "0\\0"); }, "spacing"},
    {"dicom_pixel_spacing_negative", [](auto& d) { return "info " + dicomWith(d, 0x0028, 0x0030, "-1\\1"); }, "spacing"},
    {"dicom_pixel_spacing_nan", [](auto& d) { return "info " + dicomWith(d, 0x0028, 0x0030, "nan\\1"); }, "spacing"},
    {"dicom_slope_text", [](auto& d) { return "info " + dicomWith(d, 0x0028, 0x1053, "na"); }, "RescaleSlope"},
    {"dicom_slope_zero", [](auto& d) { return "info " + dicomWith(d, 0x0028, 0x1053, "0"); }, "RescaleSlope"},
    {"dicom_intercept_inf", [](auto& d) { return "info " + dicomWith(d, 0x0028, 0x1052, "inf"); }, "RescaleIntercept"},
    {"dicom_position_nan", [](auto& d) { return "info " + dicomWith(d, 0x0020, 0x0032, "nan\\0\\0"); }, "ImagePositionPatient"},
    {"dicom_orientation_nan", [](auto& d) { return "info " + dicomWith(d, 0x0020, 0x0037, "nan\\0\\0\\0\\1\\0"); }, "ImageOrientationPatient"},
    // Recipes and label maps.
    {"recipe_not_json", [](auto& d) { return "run " + textFile(d, "r.json", "{ not json"); }, "r.json"},
    {"recipe_infinite_number",
     [](auto& d) {
       return "run " + textFile(d, "r.json", R"({"format": "osteomesh-recipe", "version": 1, "scan": "x.nii", "output": "o.nii.gz",
          "stages": [{"stage": "gaussian", "version": 1, "params": {"size": 3, "sigma": 1e999}}]})");
     },
     "1e999"},
    {"recipe_wrong_type",
     [](auto& d) {
       return "run " + textFile(d, "r.json", R"({"format": "osteomesh-recipe", "version": 1, "scan": "x.nii", "output": "o.nii.gz",
          "stages": [{"stage": "median", "version": 1, "params": {"size": "seven"}}]})");
     },
     "size"},
    {"recipe_integer_overflow",
     [](auto& d) {
       return "run " + textFile(d, "r.json", R"({"format": "osteomesh-recipe", "version": 1, "scan": "x.nii", "output": "o.nii.gz",
          "stages": [{"stage": "median", "version": 1, "params": {"size": 1e300}}]})");
     },
     "size"},
    {"recipe_params_not_object",
     [](auto& d) {
       return "run " + textFile(d, "r.json", R"({"format": "osteomesh-recipe", "version": 1, "scan": "x.nii", "output": "o.nii.gz",
          "stages": [{"stage": "median", "version": 1, "params": [1, 2]}]})");
     },
     "median"},
    {"recipe_unknown_stage",
     [](auto& d) {
       return "run " + textFile(d, "r.json", R"({"format": "osteomesh-recipe", "version": 1, "scan": "x.nii", "output": "o.nii.gz",
          "stages": [{"stage": "sharpen", "version": 1, "params": {}}]})");
     },
     "sharpen"},
    {"hu_materials_from_a_scan_elsewhere",
     [](auto& d) {
       image::Volume<int16_t> far;
       far.geom.dims = {24, 24, 16};
       far.geom.origin = {10000, 0, 0};
       far.data.assign(size_t(far.geom.voxelCount()), 1000);
       EXPECT_TRUE(io::writeImage(far, d.file("far.nii.gz")));
       return mesh(d, "--tet-size 3 --formats inp --materials hu --scan " + d.file("far.nii.gz"));
     },
     "outside the scan"},
    {"label_map_value_262",
     [](auto& d) {
       image::Volume<uint16_t> v;
       v.geom.dims = {8, 8, 8};
       v.data.assign(size_t(v.geom.voxelCount()), 262);
       EXPECT_TRUE(io::writeImage(v, d.file("big.nii.gz")));
       return "mesh " + d.file("big.nii.gz") + " --out {out}";
     },
     "8-bit"},
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class Malformed : public testing::TestWithParam<Case> {};

TEST_P(Malformed, ExitsTwoWithOneLineAndWritesNothing) {
  test::TempDir d;
  std::string args = GetParam().make(d);
  const std::string out = d.file("out");
  for (size_t at; (at = args.find("{out}")) != std::string::npos;) args.replace(at, 5, out);
  const auto before = std::distance(fs::directory_iterator(d.path()), fs::directory_iterator());
  const auto r = test::cli(args);
  EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(GetParam().needle), std::string::npos) << "expected '" << GetParam().needle << "' in: " << r.err;
  EXPECT_FALSE(fs::exists(out)) << "written despite the error: " << out;
  EXPECT_EQ(std::distance(fs::directory_iterator(d.path()), fs::directory_iterator()), before) << "a file was left behind";
  if (fs::is_directory(d.file("ph")))  // the phantom's folder holds only what the case put there
    EXPECT_EQ(std::distance(fs::directory_iterator(d.file("ph")), fs::directory_iterator()), 1) << "a file was left behind";
}

INSTANTIATE_TEST_SUITE_P(Cli, Malformed, testing::ValuesIn(kCases),
                         [](const testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

// The checks refuse only what is wrong: well-formed files of each format still open.
TEST(Malformed, WellFormedHeadersOfEachFormatStillOpen) {
  test::TempDir d;
  for (const std::string& path : {mha(d, mhaGood()), nrrd(d, "sizes: 4 4 4\nspacings: 1 1 1"), niftiWith(d, [](std::string&) {}),
                                  dicomWith(d, 0x0028, 0x0030, ".7\\.7")}) {
    const auto r = test::cli("info " + path);
    EXPECT_EQ(r.status, 0) << path << ": " << r.err;
  }
}

}  // namespace
