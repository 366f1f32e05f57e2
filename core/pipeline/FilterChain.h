#pragma once
// The enhance-and-restore chain of the workstation's filter panel (reference ch. 5): anisotropic
// diffusion, Gaussian, median and Wiener stages, the joint gaps and the cortex reach in any order, each slice-wise in
// its plane or in 3D.
// The same stages run in recipes; here they also preview one slice and apply to a box of the scan.
#include <optional>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/AnisotropicDiffusion.h"
#include "image/CortexReach.h"
#include "image/Crop.h"
#include "image/GaussianFilter.h"
#include "image/JointGaps.h"
#include "image/MedianFilter.h"
#include "image/WienerFilter.h"

namespace osteo::pipeline {

using FilterStage =
    std::variant<image::AnisoParams, image::GaussianParams, image::MedianParams, image::WienerParams, image::JointGapParams,
                 image::CortexReachParams>;
using FilterChain = std::vector<FilterStage>;

// Slice-wise stages filter the volume given in place: move it in to spare a copy.
Result<image::FloatVolume> applyFilter(image::FloatVolume in, const FilterStage& s, TaskContext& ctx);
Result<image::FloatVolume> applyChain(image::FloatVolume in, const FilterChain& chain, TaskContext& ctx);
image::Plane planeOf(const FilterStage& s);
const char* filterId(const FilterStage& s);
const char* filterName(const FilterStage& s);  // "Anisotropic diffusion"
// Every filter stage with its defaults (reference Table 9.5), in the order of FilterStage: what the
// filter panel offers.
const std::vector<FilterStage>& filterKinds();

// Slice `index` normal to voxel axis `axis`, filtered by the chain. Stages slice-wise in that same
// plane need only the slice; any other stage runs on a slab of kPreviewHalfSlab slices either side,
// which is what a 3D filter of a few iterations or voxels reaches (the slab's faces replicate), or
// of the cortex reach's millimetres.
inline constexpr int64_t kPreviewHalfSlab = 4;
Result<image::FloatVolume> previewSlice(const image::ScanVolume& scan, const FilterChain& chain, int axis,
                                        int64_t index, TaskContext& ctx);

// The scan with the chain applied inside `box` (the whole scan without one), rounded back to HU.
Result<image::ScanVolume> filterScan(const image::ScanVolume& scan, const FilterChain& chain,
                                     const std::optional<image::Box>& box, TaskContext& ctx);

nlohmann::json chainToJson(const FilterChain& chain);  // [{"stage", "version", "params"}, ...]
Result<FilterChain> chainFromJson(const nlohmann::json& j);

}  // namespace osteo::pipeline
