#pragma once
// Volume files through ITK's ImageIO: NIfTI (.nii, .nii.gz, Analyze .hdr/.img), NRRD (.nrrd, .nhdr)
// and MetaImage (.mha, .mhd). Geometry (origin, spacing, direction) is kept both ways.
#include <string>

#include "base/Result.h"
#include "image/Volume.h"

namespace osteo::io {

// Native pixel type of a file, for callers that pick the volume type.
struct ImageFileHeader {
  Geometry geom;
  std::string componentType;  // "short", "float", ...
  std::string format;         // "NIfTI", "NRRD", "MetaImage"
  int bits = 0;
};

Result<ImageFileHeader> readImageHeader(const std::string& path);

// Reads and converts to T. Fails on NaN/inf values, on more than one component and, for integer T,
// on values outside T's range.
template <class T>
Result<image::Volume<T>> readImage(const std::string& path);

// Writes through a temporary file renamed into place, so a failure leaves no partial file.
// Allowed extensions: .nii, .nii.gz, .nrrd, .mha.
template <class T>
Status writeImage(const image::Volume<T>& vol, const std::string& path);

bool isImageFileName(const std::string& path);

}  // namespace osteo::io
