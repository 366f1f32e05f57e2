#pragma once
// A loaded CT scan: the int16 HU volume with its geometry, plus the metadata and slice checks.
#include <string>
#include <vector>

#include "base/Result.h"
#include "base/TaskContext.h"
#include "image/Volume.h"
#include "io/ScanInfo.h"

namespace osteo::io {

struct Scan {
  image::ScanVolume volume;
  ScanInfo info;
};

struct DicomSeriesSummary {
  std::string uid, description, modality;
  int64_t files = 0;
};

// The metadata a volume without DICOM headers has: its size, spacing and memory.
ScanInfo infoFromVolume(const image::ScanVolume& v, const std::string& source, const std::string& format, int bits);

// Lists the DICOM series in a folder (non-DICOM files are ignored).
Result<std::vector<DicomSeriesSummary>> listDicomSeries(const std::string& folder);

// Reads a scan: a DICOM folder (seriesUid picks a series; required when it holds several), a single
// DICOM file, or NIfTI (.nii, .nii.gz), NRRD (.nrrd, .nhdr), MetaImage (.mha, .mhd), Analyze (.hdr).
// Runs the slice-consistency check and fills info.issues.
Result<Scan> readScan(const std::string& path, const std::string& seriesUid, TaskContext& ctx);

}  // namespace osteo::io
