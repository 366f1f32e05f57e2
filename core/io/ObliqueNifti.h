#pragma once
// NIfTI-1 files whose sform is slightly non-orthogonal (a scanner's or resampler's rounding: the
// TotalSegmentator scans are about 2 degrees oblique with axes 0.01 degrees off square). ITK refuses
// them ("ITK only supports orthonormal direction cosines") when no qform is set. This reader keeps
// the obliquity: spacing = the sform's column lengths, direction = its columns made orthonormal
// (Gram-Schmidt in axis order), origin = its translation; voxels as stored, with scl_slope/inter.
// Sizes are checked against what the file holds before anything large is allocated.
#include <string>
#include <vector>

#include "base/Result.h"
#include "image/Volume.h"

namespace osteo::io {

struct ObliqueNifti {
  Geometry geom;
  std::vector<double> values;  // voxel values after scaling, x fastest
  int bits = 0;                // of the stored type
  std::string componentType;   // ITK's name of the stored type: "short", "unsigned_char", ...
  bool integral = true;        // stored as integers
};

// Only for single-file .nii / .nii.gz with sform_code > 0.
Result<ObliqueNifti> readObliqueNifti(const std::string& path, bool headerOnly = false);

}  // namespace osteo::io
