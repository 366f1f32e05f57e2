#include <filesystem>

#include "io/DicomReader.h"
#include "io/HeaderCheck.h"
#include "io/ImageFile.h"
#include "io/Scan.h"
#include "io/SliceCheck.h"

namespace osteo::io {

namespace fs = std::filesystem;

ScanInfo infoFromVolume(const image::ScanVolume& v, const std::string& source, const std::string& format, int bits) {
  ScanInfo info;
  const Geometry& g = v.geom;
  info.source = source;
  info.format = format;
  info.bitsAllocated = info.bitsStored = bits;
  info.columns = g.dims[0];
  info.rows = g.dims[1];
  info.slices = g.dims[2];
  info.pixelSpacingMm[0] = g.spacing[0];
  info.pixelSpacingMm[1] = g.spacing[1];
  info.sliceSpacingMm = info.sliceThicknessMm = g.spacing[2];
  info.memoryBytes = v.bytes();
  return info;
}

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
  } else if (auto regular = checkRegularFile(path); !regular) {
    return regular.error();  // a FIFO would block the first read forever
  } else if (isImageFileName(path)) {
    auto vol = readImage<int16_t>(path);
    if (!vol) return vol.error();
    Scan s;
    s.volume = std::move(vol).value();
    auto header = readImageHeader(path);
    s.info = infoFromVolume(s.volume, path, header ? header->format : "", header ? header->bits : 16);
    scan = std::move(s);
  } else if (looksLikeDicom(path)) {
    scan = readDicomFiles({path}, seriesUid, path, ctx);
  } else {
    return badInput("not a DICOM file or a known image format: " + path);
  }
  if (!scan) return scan;
  if (ctx.cancelled()) return cancelledError();
  checkSlices(scan.value());
  return scan;
}

}  // namespace osteo::io
