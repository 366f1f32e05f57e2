// Recipe JSON round trips, parameter validation and the per-bone presets.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "TempDir.h"
#include "document/Project.h"
#include "base/ParamsJson.h"
#include "pipeline/Presets.h"
#include "pipeline/Recipe.h"

using namespace osteo;

TEST(Recipe, JsonRoundTripOfEveryStage) {
  pipeline::Recipe r;
  r.scan = "/data/scan";
  r.seriesUid = "1.2.3";
  r.output = "out.nii.gz";
  r.label = {7, "fibula", {1, 2, 3}, false, 0.5};
  io::ReplaceSlicesParams rs;
  rs.slices = {4, 9};
  segmentation::TableRemovalParams tr;
  tr.openingMm = 7;
  image::CropParams crop;
  crop.roi = {1, 2, 3, 40, 50, 60};
  image::StretchParams st;
  st.points = {{0, 0}, {100, 50}};
  image::AnisoParams an;
  an.plane = image::Plane::Coronal;
  an.iterations = 4;
  image::GaussianParams ga;
  ga.sigma = 1.5;
  image::MedianParams me;
  me.plane = image::Plane::Volume3D;
  image::WienerParams wi;
  wi.noise = 12;
  segmentation::IntensityRegionParams ir;
  ir.lower = 201.5;
  segmentation::SnakeParams sn;
  sn.bubbles = {{{1, 2, 3}, 4.5}, {{7, 8, 9}, 1}};
  sn.solver = segmentation::LevelSetSolver::NarrowBand;
  segmentation::ComponentsParams cc;
  cc.keepLargest = false;
  cc.minVoxels = 99;
  r.stages = {rs, tr, crop, st, an, ga, me, wi, ir, sn, segmentation::HoleFillParams{}, cc};
  test::TempDir dir;
  ASSERT_TRUE(pipeline::saveRecipe(r, dir.file("r.json")));
  auto back = pipeline::loadRecipe(dir.file("r.json"));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(pipeline::recipeToJson(*back), pipeline::recipeToJson(r));
  EXPECT_EQ(back->label, r.label);
  ASSERT_EQ(back->stages.size(), 12u);
  EXPECT_EQ(back->find<segmentation::SnakeParams>()->bubbles, sn.bubbles);
  EXPECT_EQ(back->find<image::AnisoParams>()->plane, image::Plane::Coronal);
  EXPECT_EQ(back->find<image::CropParams>()->roi, crop.roi);
}

TEST(Recipe, RejectsUnknownStagesBadValuesAndOutOfRangeParameters) {
  auto parse = [](const char* text) { return pipeline::recipeFromJson(nlohmann::json::parse(text)); };
  EXPECT_FALSE(parse(R"({"stages": []})"));
  // Found by fuzz_recipe: a "format" that is not a string threw a type error out of the reader.
  EXPECT_FALSE(parse(R"({"format": 1})"));
  EXPECT_FALSE(parse(R"({"format": ["osteomesh-recipe"]})"));
  EXPECT_FALSE(document::projectFromJson(nlohmann::json::parse(R"({"format": {}, "scan": "x"})")));
  auto unknown = parse(R"({"format": "osteomesh-recipe", "stages": [{"stage": "sharpen"}]})");
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().message.find("sharpen"), std::string::npos);
  auto range = parse(R"({"format": "osteomesh-recipe", "stages": [{"stage": "aniso", "params": {"step": 3}}]})");
  ASSERT_FALSE(range);
  EXPECT_NE(range.error().message.find("step"), std::string::npos);
  auto type = parse(R"({"format": "osteomesh-recipe", "stages": [{"stage": "median", "params": {"size": "big"}}]})");
  ASSERT_FALSE(type);
  auto plane = parse(R"({"format": "osteomesh-recipe", "stages": [{"stage": "gaussian", "params": {"plane": "oblique"}}]})");
  EXPECT_FALSE(plane);
  // Found by fuzz_recipe: a float beyond int64 in a list of whole numbers was cast (undefined behaviour).
  for (const char* bad : {R"({"stage": "crop", "params": {"roi": [0, 0, 0, 3.3e101, 1, 1]}})",
                          R"({"stage": "surface", "params": {"divisions": [1e300, 10, 10]}})",
                          R"({"stage": "crop", "params": {"roi": [0, 0, 0.5, 3, 1, 1]}})",
                          R"({"stage": "region_competition", "params": {"bubbles": [{"center": [1e30, 2, 3], "radius_mm": 2}]}})"}) {
    auto r = parse((std::string(R"({"format": "osteomesh-recipe", "stages": [)") + bad + "]}").c_str());
    EXPECT_FALSE(r) << bad;
  }
  EXPECT_FALSE(parse(R"({"format": "osteomesh-recipe", "label": {"value": 6, "name": "t", "color": [1e10, 0, 0]}})"));
  // A misspelt field is refused by name, not silently left at its default.
  auto typo = parse(R"({"format": "osteomesh-recipe", "stages": [{"stage": "aniso", "params": {"itesations": 10}}]})");
  ASSERT_FALSE(typo);
  EXPECT_NE(typo.error().message.find("unknown parameter 'itesations'"), std::string::npos) << typo.error().message;
}

TEST(Recipe, SetParameterChangesOneFieldOfTheFirstStageOfItsId) {
  pipeline::Recipe r;
  r.stages = {image::AnisoParams{}, image::GaussianParams{}};
  ASSERT_TRUE(pipeline::setParameter(r, "aniso.iterations=12"));
  ASSERT_TRUE(pipeline::setParameter(r, "gaussian.plane=coronal"));  // not JSON: taken as text
  EXPECT_EQ(r.find<image::AnisoParams>()->iterations, 12);
  EXPECT_EQ(r.find<image::GaussianParams>()->plane, image::Plane::Coronal);
  for (const char* bad : {"aniso", "aniso.iterations", ".iterations=3", "aniso.=3", "aniso.iterations=many",
                          "aniso.iterations=2.5", "aniso.step=nan", "aniso.itesations=3", "median.size=3"}) {
    const auto before = pipeline::recipeToJson(r);
    auto s = pipeline::setParameter(r, bad);
    EXPECT_FALSE(s) << bad;
    if (!s) EXPECT_NE(s.error().message.find("--set"), std::string::npos) << s.error().message;
    EXPECT_EQ(pipeline::recipeToJson(r), before) << bad << " changed the recipe";
  }
}

TEST(Recipe, TheSurfaceStageIsMadeOfTheStagesOwnParametersUnderItsFlatNames) {
  const nlohmann::json j = osteo::paramsToJson(surface::SurfaceParams{});
  for (const char* key : {"smooth_method", "smooth_iterations", "relaxation", "convergence", "pass_band", "max_displacement",
                          "smooth2_iterations", "reduction", "feature_angle", "max_aspect", "max_distance", "divisions",
                          "max_repair_displacement", "max_repair_hole_edges", "remesh"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_FALSE(j.contains("iterations"));  // the smoothing stage's own name stays inside
  auto p = osteo::paramsFromJson<surface::SurfaceParams>(
      {{"smooth_iterations", 20}, {"reduction", 0.5}, {"divisions", {40, 40, 40}}, {"max_repair_displacement", 0.02}});
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_EQ(p->smooth.iterations, 20);
  EXPECT_EQ(p->decimate.reduction, 0.5);
  EXPECT_EQ(p->cluster.divisions[2], 40);
  EXPECT_EQ(p->repair.maxDisplacement, 0.02);
  // The stages' ranges hold under the recipe's names.
  auto bad = osteo::paramsFromJson<surface::SurfaceParams>({{"smooth_iterations", -1}});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("smooth_iterations"), std::string::npos) << bad.error().message;
}

TEST(Presets, EveryBlockIsTypedAndCheckedWhenLoaded) {
  test::TempDir d;
  const std::string recipe = R"("format": "osteomesh-recipe", "stages": [])";
  auto write = [&](const std::string& name, const std::string& extra) {
    std::ofstream(d.file(name + ".json")) << "{" << recipe << extra << "}";
  };
  write("good", R"(, "description": "ok", "contrast": {"level": 100, "window": 300},
                   "surface": {"sqcs": {"divisions": [40, 40, 40], "smooth_iterations": 20}})");
  write("contrast_text", R"(, "contrast": {"level": "high"})");
  write("contrast_zero_window", R"(, "contrast": {"window": 0})");
  write("surface_typo", R"(, "surface": {"sds": {"smooth_iteration": 20}})");
  write("surface_unknown_recipe", R"(, "surface": {"marching": {}})");
  write("surface_not_object", R"(, "surface": [1])");
  write("description_number", R"(, "description": 5)");
  const char* old = std::getenv("OSTEO_PRESETS");
  const std::string saved = old ? old : "";
  setenv("OSTEO_PRESETS", d.path().c_str(), 1);
  auto good = pipeline::loadPresetFile("good");
  ASSERT_TRUE(good) << good.error().message;
  EXPECT_EQ(good->description, "ok");
  EXPECT_EQ(good->contrast->window, 300);
  surface::SurfaceParams sqcs;
  sqcs.recipe = surface::SurfaceRecipeKind::Sqcs;
  EXPECT_EQ(good->surfaceFor(sqcs).cluster.divisions[1], 40);
  EXPECT_EQ(good->surfaceFor(sqcs).smooth.iterations, 20);
  EXPECT_EQ(good->surfaceFor({}).smooth.iterations, 500);  // no SDS block: the defaults
  for (const char* bad : {"contrast_text", "contrast_zero_window", "surface_typo", "surface_unknown_recipe",
                          "surface_not_object", "description_number"}) {
    auto p = pipeline::loadPresetFile(bad);
    ASSERT_FALSE(p) << bad;
    EXPECT_NE(p.error().message.find(bad + std::string(".json")), std::string::npos) << p.error().message;
  }
  if (old)
    setenv("OSTEO_PRESETS", saved.c_str(), 1);
  else
    unsetenv("OSTEO_PRESETS");
}

TEST(Presets, TheSevenBonesCarryTheReferenceParameters) {
  EXPECT_EQ(pipeline::presetNames(),
            (std::vector<std::string>{"femur", "fibula", "humerus", "mandible", "neck-shoulder", "patella", "radius",
                                      "skull", "spine", "tibia", "ulna"}));
  // Head and spine (issue 16: a head CT had none): each names its bones, and the mandible's upper
  // threshold stays below enamel so that closed teeth do not join it to the maxilla.
  auto mandible = pipeline::loadPreset("mandible");
  ASSERT_TRUE(mandible) << mandible.error().message;
  EXPECT_EQ(mandible->label.name, "mandible");
  EXPECT_EQ(mandible->labelTable.find(8)->name, "skull");
  EXPECT_LT(mandible->find<segmentation::IntensityRegionParams>()->upper, 2000);
  auto skull = pipeline::loadPreset("skull");
  ASSERT_TRUE(skull) << skull.error().message;
  EXPECT_EQ(skull->label.name, "skull");
  EXPECT_FALSE(skull->find<segmentation::SolidifyParams>()->sliceFill);
  EXPECT_FALSE(skull->find<segmentation::SolidifyParams>()->surroundFill);  // the cranial cavity is no bone
  auto spine = pipeline::loadPreset("spine");
  ASSERT_TRUE(spine) << spine.error().message;
  EXPECT_EQ(spine->labelTable.labels.size(), 25u);
  EXPECT_EQ(spine->labelTable.find(26)->name, "C7");
  EXPECT_EQ(spine->labelTable.find(44)->name, "sacrum");
  auto neck = pipeline::loadPreset("neck-shoulder");  // several bones in one run, each named
  ASSERT_TRUE(neck) << neck.error().message;
  EXPECT_EQ(neck->labelTable.find(14)->name, "C7");
  EXPECT_FALSE(neck->find<segmentation::SolidifyParams>()->sliceFill);
  EXPECT_FALSE(neck->find<segmentation::SolidifyParams>()->surroundFill);
  std::vector<segmentation::EdgeTrimParams> trims;  // the partial-volume halo off the small bones
  for (const auto& st : neck->stages)
    if (const auto* t = std::get_if<segmentation::EdgeTrimParams>(&st)) trims.push_back(*t);
  ASSERT_EQ(trims.size(), 2u);
  EXPECT_EQ(trims[0].fraction, 0.15);
  EXPECT_EQ(trims[0].scale, "extremes");
  EXPECT_TRUE(trims[0].labels.empty());
  EXPECT_EQ(trims[1].scale, "tissues");  // then the vertebrae's voxels mostly soft tissue
  EXPECT_EQ(trims[1].fraction, 0.5);
  EXPECT_EQ(trims[1].labels, (std::vector<int>{8, 9, 10, 11, 12, 13, 14, 15, 16, 17}));
  EXPECT_FALSE(spine->find<segmentation::SolidifyParams>()->surroundFill);  // nor is the spinal canal
  for (const auto* r : {&*skull, &*spine, &*neck, &*mandible})  // a rim would close the arch's ring around the canal
    EXPECT_EQ(r->find<segmentation::SolidifyParams>()->rimMm, 0) << r->label.name;
  auto tibia = pipeline::loadPreset("tibia");
  ASSERT_TRUE(tibia) << tibia.error().message;
  EXPECT_EQ(tibia->label.name, "tibia");
  EXPECT_TRUE(tibia->find<segmentation::SolidifyParams>()->surroundFill);  // an epiphysis's cancellous cavity is bone
  EXPECT_FALSE(tibia->find<segmentation::EdgeTrimParams>());  // measured on the neck's small bones only
  auto* ir = tibia->find<segmentation::IntensityRegionParams>();
  ASSERT_TRUE(ir);
  for (const char* bone : {"humerus", "radius", "ulna", "femur", "patella", "tibia", "fibula"}) {
    auto r = pipeline::loadPreset(bone);  // the rim closes the thin cortex the snake left, at the bone threshold
    ASSERT_TRUE(r) << bone;
    EXPECT_GT(r->find<segmentation::SolidifyParams>()->rimMm, 0) << bone;
    EXPECT_EQ(r->find<segmentation::SolidifyParams>()->rimHu, r->find<segmentation::IntensityRegionParams>()->lower) << bone;
  }
  EXPECT_EQ(ir->lower, 170);  // Table 9.6
  EXPECT_EQ(ir->upper, 2156);
  EXPECT_EQ(ir->smoothness, 10);
  auto* an = tibia->find<image::AnisoParams>();
  ASSERT_TRUE(an);  // Table 9.5: N = 10, kappa = 40, lambda = 0.25, sagittal
  EXPECT_EQ(an->iterations, 10);
  EXPECT_EQ(an->conductance, 40);
  EXPECT_EQ(an->step, 0.25);
  EXPECT_EQ(an->plane, image::Plane::Sagittal);
  auto femur = pipeline::loadPreset("femur");
  ASSERT_TRUE(femur);
  EXPECT_TRUE(femur->find<image::GaussianParams>());
  EXPECT_EQ(femur->find<image::MedianParams>()->size, 7);
  EXPECT_EQ(femur->find<segmentation::SnakeParams>()->propagation, 3);  // Table 9.7
  auto humerus = pipeline::loadPreset("humerus");
  ASSERT_TRUE(humerus);
  EXPECT_EQ(humerus->find<image::WienerParams>()->size, 7);
  EXPECT_EQ(humerus->find<segmentation::SnakeParams>()->curvature, 0.2);
  auto patella = pipeline::loadPresetFile("patella");
  ASSERT_TRUE(patella);
  ASSERT_TRUE(patella->contrast);
  EXPECT_EQ(patella->contrast->level, 109);
  surface::SurfaceParams sqcs;
  sqcs.recipe = surface::SurfaceRecipeKind::Sqcs;
  sqcs.label = 9;
  const auto patellaSqcs = patella->surfaceFor(sqcs);
  EXPECT_EQ(patellaSqcs.cluster.divisions[0], 50);  // SQCS Table 9.7
  EXPECT_EQ(patellaSqcs.label, 9);          // what the preset does not set is kept
  auto ulna = pipeline::loadPresetFile("ulna");
  ASSERT_TRUE(ulna);
  EXPECT_EQ(ulna->surfaceFor({}).decimate.reduction, 0.9);  // SDS Table 9.6
  auto fibula = pipeline::loadPresetFile("fibula");
  ASSERT_TRUE(fibula);
  surface::SurfaceParams smooth;
  smooth.recipe = surface::SurfaceRecipeKind::Smooth;
  EXPECT_EQ(fibula->surfaceFor(smooth).smooth2Iterations, 100);  // SMOOTH takes SDS's table
  EXPECT_FALSE(pipeline::loadPreset("pelvis"));  // no such preset: an error
}
