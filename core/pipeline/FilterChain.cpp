#include "pipeline/FilterChain.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "image/SliceWise.h"
#include "pipeline/Recipe.h"

namespace osteo::pipeline {

Result<image::FloatVolume> applyFilter(image::FloatVolume in, const FilterStage& s, TaskContext& ctx) {
  return std::visit(
      [&](const auto& p) -> Result<image::FloatVolume> {
        using P = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<P, image::AnisoParams>) return image::anisotropicDiffusion(std::move(in), p, ctx);
        else if constexpr (std::is_same_v<P, image::GaussianParams>) return image::gaussianFilter(std::move(in), p, ctx);
        else if constexpr (std::is_same_v<P, image::MedianParams>) return image::medianFilter(std::move(in), p, ctx);
        else if constexpr (std::is_same_v<P, image::WienerParams>) return image::wienerFilter(std::move(in), p, ctx);
        else if constexpr (std::is_same_v<P, image::JointGapParams>) return image::openJointGaps(std::move(in), p, ctx);
        else return image::dropFarFromCortex(std::move(in), p, ctx);
      },
      s);
}

Result<image::FloatVolume> applyChain(image::FloatVolume in, const FilterChain& chain, TaskContext& ctx) {
  image::FloatVolume v = std::move(in);
  for (const auto& s : chain) {
    auto out = applyFilter(std::move(v), s, ctx);
    if (!out) return out.error();
    if (ctx.cancelled()) return cancelledError();
    v = std::move(out).value();
  }
  return v;
}

image::Plane planeOf(const FilterStage& s) {
  return std::visit([](const auto& p) { return p.plane; }, s);
}

const char* filterId(const FilterStage& s) {
  return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::kStage; }, s);
}

const char* filterName(const FilterStage& s) {
  return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::kName; }, s);
}

namespace {
template <size_t... I>
std::vector<FilterStage> defaultsOf(std::index_sequence<I...>) {
  return {FilterStage(std::variant_alternative_t<I, FilterStage>{})...};
}
}  // namespace

const std::vector<FilterStage>& filterKinds() {
  static const std::vector<FilterStage> all = defaultsOf(std::make_index_sequence<std::variant_size_v<FilterStage>>{});
  return all;
}

Result<image::FloatVolume> previewSlice(const image::ScanVolume& scan, const FilterChain& chain, int axis,
                                        int64_t index, TaskContext& ctx) {
  const bool inPlane = std::all_of(chain.begin(), chain.end(), [axis](const FilterStage& s) {
    return image::normalAxis(planeOf(s)) == axis;
  });
  int64_t half = inPlane ? 0 : kPreviewHalfSlab;
  // The cortex reach looks farther than a few slices: its slab spans the reach, or the preview would
  // take away what the cortex beyond the slab keeps.
  for (const FilterStage& s : chain)
    if (const auto* c = std::get_if<image::CortexReachParams>(&s); c && image::normalAxis(c->plane) != axis)
      half = std::max(half, int64_t(std::ceil(c->reachMm / scan.geom.spacing[axis])));
  image::Box slab{{0, 0, 0}, {scan.geom.dims[0] - 1, scan.geom.dims[1] - 1, scan.geom.dims[2] - 1}};
  slab.lo[axis] = std::max<int64_t>(0, index - half);
  slab.hi[axis] = std::min<int64_t>(scan.geom.dims[axis] - 1, index + half);
  auto out = applyChain(image::cropAs<float>(scan, slab), chain, ctx);
  if (!out) return out.error();
  return image::extractSlice(*out, axis, index - slab.lo[axis]);
}

Result<image::ScanVolume> filterScan(const image::ScanVolume& scan, const FilterChain& chain,
                                     const std::optional<image::Box>& box, TaskContext& ctx) {
  const image::Box b = box ? *box
                           : image::Box{{0, 0, 0}, {scan.geom.dims[0] - 1, scan.geom.dims[1] - 1, scan.geom.dims[2] - 1}};
  if (auto s = image::checkBox(b, scan.geom); !s) return s.error();
  auto out = applyChain(image::cropAs<float>(scan, b), chain, ctx);
  if (!out) return out.error();
  image::ScanVolume part;
  part.geom = out->geom;
  part.data.resize(out->data.size());
  std::transform(out->data.begin(), out->data.end(), part.data.begin(), [](float v) {
    return int16_t(std::clamp(std::lround(v), -32768L, 32767L));
  });
  image::ScanVolume result = scan;
  image::paste(result, part, b);
  return result;
}

nlohmann::json chainToJson(const FilterChain& chain) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& s : chain) std::visit([&](const auto& p) { j.push_back(stageToJson(Stage(p))); }, s);
  return j;
}

Result<FilterChain> chainFromJson(const nlohmann::json& j) {
  if (!j.is_array()) return badInput("filter chain: expected an array of stages");
  FilterChain chain;
  for (const auto& e : j) {
    auto s = stageFromJson(e);
    if (!s) return s.error();
    bool isFilter = false;
    std::visit(
        [&](const auto& p) {
          using P = std::decay_t<decltype(p)>;
          if constexpr (std::is_constructible_v<FilterStage, P>) {
            chain.push_back(p);
            isFilter = true;
          }
        },
        *s);
    if (!isFilter) return badInput(std::string("filter chain: '") + stageId(*s) + "' is not a filter stage");
  }
  return chain;
}

}  // namespace osteo::pipeline
