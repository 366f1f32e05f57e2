#pragma once
// Checks a volume file must pass before its voxels are allocated or it is handed to ITK: a header
// that lies about its size, NaN or zero spacing, a non-finite origin or direction, a FIFO that would
// block the read forever, or a scan larger than the memory free. Each failure names the file.
#include <cstdint>
#include <string>

#include "base/Result.h"
#include "image/Volume.h"

namespace osteo::io {

// An existing regular file (not a folder, FIFO or device).
Status checkRegularFile(const std::string& path);

// NIfTI-1 (.nii, .nii.gz, either byte order): the fields ITK trusts. A NaN in the sform makes ITK
// abort inside ReadImageInformation, where nothing can catch it; a vox_offset or a size past the
// end of the file would be zero-filled.
Status checkNiftiHeader(const std::string& path);

// MetaImage (.mha, .mhd) and NRRD (.nrrd, .nhdr) text headers: every number of the size, spacing,
// origin and direction fields finite (NRRD's "nan" spacing means unknown, which ITK turns into
// 1 mm) and spacings > 0; read before ITK, whose MetaIO prints its own complaints.
Status checkTextHeader(const std::string& path);

// Spacing finite and > 0, origin finite, direction finite with orthonormal columns.
Status checkGeometry(const Geometry& g, const std::string& path);

// The voxels the header claims against what the file can hold (raw: its length; compressed: the
// most deflate can expand it) and against the memory free.
Status checkDataSize(const std::string& path, int64_t voxels, int componentBytes);

}  // namespace osteo::io
