#pragma once
// DICOM series reading with GDCM: the header scan of a folder, grouping by SeriesInstanceUID,
// ordering by ImagePositionPatient along the slice normal, and the pixel read with rescale to HU.
#include <string>
#include <vector>

#include "base/Result.h"
#include "base/TaskContext.h"
#include "io/Scan.h"

namespace osteo::io {

// True if the file starts like DICOM (preamble + "DICM"), the test used to route single files.
bool looksLikeDicom(const std::string& path);

// Reads the series `seriesUid` of `files` ("" = the only one); `source` names the input in messages.
Result<Scan> readDicomFiles(const std::vector<std::string>& files, const std::string& seriesUid,
                            const std::string& source, TaskContext& ctx);

}  // namespace osteo::io
