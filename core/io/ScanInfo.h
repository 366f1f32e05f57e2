#pragma once
// What `osteomesh-cli info` prints: acquisition metadata (reference Tables 9.1, 9.2) and the
// slice-consistency findings, each naming the file it concerns.
#include <cstdint>
#include <string>
#include <vector>

namespace osteo::io {

enum class SliceIssueKind { Gap, NonUniformSpacing, Defective };

struct SliceIssue {
  SliceIssueKind kind;
  int64_t slice = -1;    // index in the sorted volume (for a gap: the slice after it)
  std::string file;      // file name of that slice ("" for single-file formats)
  std::string detail;    // human-readable figures
};

struct ScanInfo {
  std::string source;  // path as given
  std::string format;  // "DICOM series", "NIfTI", ...
  std::string seriesUid, seriesDescription;
  std::string modality, manufacturer, model, scanOptions;
  double kvp = 0, tubeCurrentMa = 0, exposureMas = 0;   // 0 = not recorded
  double sliceThicknessMm = 0, sliceSpacingMm = 0;       // spacing from positions
  double pixelSpacingMm[2] = {0, 0};                      // row (x), column (y)
  int64_t rows = 0, columns = 0, slices = 0;
  int bitsStored = 0, bitsAllocated = 0;
  double rescaleSlope = 1, rescaleIntercept = 0;
  int64_t memoryBytes = 0;                                // of the loaded int16 HU volume
  std::vector<std::string> sliceFiles;                    // sorted order; empty for single files
  std::vector<double> slicePositionsMm;                   // along the slice normal
  std::vector<SliceIssue> issues;
};

const char* toString(SliceIssueKind k);

}  // namespace osteo::io
