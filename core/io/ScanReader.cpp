#include <filesystem>

#include "io/DicomReader.h"
#include "io/ImageFile.h"
#include "io/Scan.h"
#include "io/SliceCheck.h"

namespace osteo::io {

namespace fs = std::filesystem;

Result<Scan> readScan(const std::string& path, const std::string& seriesUid, TaskContext& ctx) {
  Result<Scan> scan = badInput("");
  if (fs::is_directory(path)) {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(path))
      if (e.is_regular_file()) files.push_back(e.path().string());
    if (files.empty()) return badInput("folder " + path + " is empty");
    scan = readDicomFiles(files, seriesUid, path, ctx);
  } else if (!fs::exists(path)) {
    return badInput("no such file or folder: " + path);
  } else if (isImageFileName(path)) {
    auto vol = readImage<int16_t>(path);
    if (!vol) return vol.error();
    Scan s;
    s.volume = std::move(vol).value();
    const Geometry& g = s.volume.geom;
    s.info.source = path;
    auto header = readImageHeader(path);
    s.info.format = header ? header->format : "";
    s.info.bitsAllocated = s.info.bitsStored = header ? header->bits : 16;
    s.info.columns = g.dims[0];
    s.info.rows = g.dims[1];
    s.info.slices = g.dims[2];
    s.info.pixelSpacingMm[0] = g.spacing[0];
    s.info.pixelSpacingMm[1] = g.spacing[1];
    s.info.sliceSpacingMm = s.info.sliceThicknessMm = g.spacing[2];
    s.info.memoryBytes = s.volume.bytes();
    scan = std::move(s);
  } else if (looksLikeDicom(path)) {
    scan = readDicomFiles({path}, seriesUid, path, ctx);
  } else {
    return badInput("not a DICOM file or a known image format: " + path);
  }
  if (!scan) return scan;
  checkSlices(scan.value());
  return scan;
}

}  // namespace osteo::io
