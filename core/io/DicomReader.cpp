#include "io/DicomReader.h"

#include <gdcmImageReader.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <tuple>

#include "base/Median.h"
#include "base/Parallel.h"
#include "io/DicomParser.h"
#include "io/HeaderCheck.h"
#include "io/QuietLibraries.h"

namespace osteo::io {
namespace {

namespace fs = std::filesystem;

constexpr DicomTag kSeriesUid = dicomTag(0x0020, 0x000e), kSeriesDescription = dicomTag(0x0008, 0x103e),
                   kModality = dicomTag(0x0008, 0x0060), kManufacturer = dicomTag(0x0008, 0x0070),
                   kModel = dicomTag(0x0008, 0x1090), kKvp = dicomTag(0x0018, 0x0060),
                   kTubeCurrent = dicomTag(0x0018, 0x1151), kExposure = dicomTag(0x0018, 0x1152),
                   kScanOptions = dicomTag(0x0018, 0x0022), kThickness = dicomTag(0x0018, 0x0050),
                   kPixelSpacing = dicomTag(0x0028, 0x0030), kRows = dicomTag(0x0028, 0x0010),
                   kColumns = dicomTag(0x0028, 0x0011), kBitsAllocated = dicomTag(0x0028, 0x0100),
                   kBitsStored = dicomTag(0x0028, 0x0101), kPixelRepresentation = dicomTag(0x0028, 0x0103),
                   kIntercept = dicomTag(0x0028, 0x1052), kSlope = dicomTag(0x0028, 0x1053),
                   kPosition = dicomTag(0x0020, 0x0032), kOrientation = dicomTag(0x0020, 0x0037),
                   kSamples = dicomTag(0x0028, 0x0002);

struct FileHeader {
  std::string path, name;
  DicomHeader dicom;
  Vec3 position{0, 0, 0};
  bool hasPosition = false;
  std::vector<double> orientation;
  int64_t rows = 0, columns = 0;
  double slope = 1, intercept = 0;
};

Result<FileHeader> readHeader(const std::string& path) {
  FileHeader h;
  h.path = path;
  h.name = fs::path(path).filename().string();
  thread_local std::vector<char> bytes;
  if (auto st = readFileBytes(path, bytes); !st) return st.error();
  auto parsed = parseDicom(bytes, h.name);
  if (!parsed) return parsed.error();
  h.dicom = std::move(parsed).value();
  // A field that is present must hold its numbers: text there is an error, not the default.
  for (auto [tag, count, name] : {std::tuple{kPosition, size_t(3), "ImagePositionPatient"},
                                  {kOrientation, size_t(6), "ImageOrientationPatient"},
                                  {kSlope, size_t(1), "RescaleSlope"},
                                  {kIntercept, size_t(1), "RescaleIntercept"}})
    if (!h.dicom.text(tag).empty() && h.dicom.numbers(tag).size() != count)
      return badInput(h.name + ": " + name + " '" + h.dicom.text(tag) + "' is not " + std::to_string(count) +
                      (count == 1 ? " number" : " numbers"));
  const auto pos = h.dicom.numbers(kPosition);
  h.hasPosition = pos.size() == 3;
  if (h.hasPosition) h.position = {pos[0], pos[1], pos[2]};
  h.orientation = h.dicom.numbers(kOrientation);
  h.rows = h.dicom.unsignedShort(kRows, 0);
  h.columns = h.dicom.unsignedShort(kColumns, 0);
  h.slope = h.dicom.number(kSlope, 1);
  h.intercept = h.dicom.number(kIntercept, 0);
  return h;
}

std::vector<std::string> folderFiles(const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.is_regular_file()) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// Headers of the DICOM files among `files`; files without the DICM preamble are skipped, a DICOM
// file that cannot be parsed is an error naming it.
Result<std::vector<FileHeader>> readHeaders(const std::vector<std::string>& files, const TaskContext& ctx) {
  std::vector<std::optional<FileHeader>> slots(files.size());
  std::mutex m;
  std::string firstError;
  parallelFor(0, int64_t(files.size()), [&](int64_t i) {
    if (ctx.cancelled() || !looksLikeDicom(files[i])) return;
    auto h = readHeader(files[i]);
    if (h) {
      slots[i] = std::move(h).value();
    } else {
      std::lock_guard lock(m);
      if (firstError.empty()) firstError = h.error().message;
    }
  });
  if (ctx.cancelled()) return cancelledError();
  if (!firstError.empty()) return badInput(firstError);
  std::vector<FileHeader> out;
  for (auto& s : slots)
    if (s) out.push_back(std::move(*s));
  return out;
}

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

template <class S>
void storeHu(const S* src, int64_t n, double slope, double intercept, int16_t* dst) {
  for (int64_t i = 0; i < n; ++i) {
    const double hu = std::round(double(src[i]) * slope + intercept);
    dst[i] = int16_t(std::clamp(hu, -32768.0, 32767.0));
  }
}

// Decodes compressed pixel data with GDCM (the file structure was validated by parseDicom).
Status decodeWithGdcm(const FileHeader& h, std::vector<char>& raw) {
  gdcm::ImageReader reader;
  reader.SetFileName(h.path.c_str());
  if (!reader.Read()) return badInput("cannot decode the pixel data of " + h.name);
  const gdcm::Image& img = reader.GetImage();
  raw.resize(img.GetBufferLength());
  if (!img.GetBuffer(raw.data())) return badInput(h.name + ": compressed pixel data cannot be decoded");
  return ok();
}

// Reads one file's pixels into `dst` (rows x columns int16 HU).
Status readPixels(const FileHeader& h, int16_t* dst) {
  const DicomHeader& d = h.dicom;
  if (!d.hasPixelData) return badInput(h.name + " holds no pixel data");
  if (d.unsignedShort(kSamples, 1) != 1) return badInput(h.name + ": colour images are not CT scans");
  const int bits = d.unsignedShort(kBitsAllocated, 16);
  const bool isSigned = d.unsignedShort(kPixelRepresentation, 0) == 1;
  if (bits != 8 && bits != 16 && bits != 32) return badInput(h.name + ": unsupported BitsAllocated " + std::to_string(bits));
  const int64_t n = h.rows * h.columns, need = n * bits / 8;
  thread_local std::vector<char> raw;  // reused: see readFileBytes
  if (d.nativePixels()) {  // its length was checked against `need` before the volume was allocated
    std::ifstream in(h.path, std::ios::binary);
    raw.resize(size_t(need));
    in.seekg(d.pixelOffset);
    if (!in.read(raw.data(), need)) return ioError("cannot read the pixels of " + h.name);
  } else {
    if (auto s = decodeWithGdcm(h, raw); !s) return s;
    if (int64_t(raw.size()) < need) return badInput(h.name + ": decoded pixel data is too short");
  }
  const char* p = raw.data();
  if (bits == 8) isSigned ? storeHu(reinterpret_cast<const int8_t*>(p), n, h.slope, h.intercept, dst)
                          : storeHu(reinterpret_cast<const uint8_t*>(p), n, h.slope, h.intercept, dst);
  else if (bits == 16) isSigned ? storeHu(reinterpret_cast<const int16_t*>(p), n, h.slope, h.intercept, dst)
                                : storeHu(reinterpret_cast<const uint16_t*>(p), n, h.slope, h.intercept, dst);
  else isSigned ? storeHu(reinterpret_cast<const int32_t*>(p), n, h.slope, h.intercept, dst)
                : storeHu(reinterpret_cast<const uint32_t*>(p), n, h.slope, h.intercept, dst);
  return ok();
}

}  // namespace

bool looksLikeDicom(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[132] = {};
  in.read(head, sizeof head);
  return in.gcount() == 132 && std::memcmp(head + 128, "DICM", 4) == 0;
}

Result<std::vector<DicomSeriesSummary>> listDicomSeries(const std::string& folder) {
  if (!fs::is_directory(folder)) return badInput("not a folder: " + folder);
  auto headers = readHeaders(folderFiles(folder), TaskContext{});
  if (!headers) return headers.error();
  std::map<std::string, DicomSeriesSummary> bySeries;
  for (const auto& h : *headers) {
    const std::string uid = h.dicom.text(kSeriesUid);
    auto& e = bySeries[uid];
    e.uid = uid;
    e.description = h.dicom.text(kSeriesDescription);
    e.modality = h.dicom.text(kModality);
    ++e.files;
  }
  std::vector<DicomSeriesSummary> out;
  for (auto& [uid, e] : bySeries) out.push_back(e);
  return out;
}

Result<Scan> readDicomFiles(const std::vector<std::string>& files, const std::string& seriesUid,
                            const std::string& source, TaskContext& ctx) {
  quietLibraries();  // Debian's GDCM prints warnings on stderr; our own messages say what matters
  auto all = readHeaders(files, ctx);
  if (!all) return all.error();
  std::vector<FileHeader> headers;
  std::map<std::string, int> series;
  for (auto& h : *all) {
    const std::string uid = h.dicom.text(kSeriesUid);
    ++series[uid];
    if (seriesUid.empty() || uid == seriesUid) headers.push_back(std::move(h));
  }
  if (series.empty()) return badInput("no DICOM files in " + source);
  if (seriesUid.empty() && series.size() > 1) {
    std::string list;
    for (const auto& [uid, n] : series) list += " " + uid + " (" + std::to_string(n) + " files)";
    return badInput(source + " holds " + std::to_string(series.size()) + " series; pick one by SeriesInstanceUID:" + list);
  }
  if (headers.empty()) return badInput("series " + seriesUid + " is not in " + source);
  for (const auto& h : headers) {
    if (h.rows <= 0 || h.columns <= 0) return badInput(h.name + " has no image (Rows/Columns missing)");
    if (!std::isfinite(h.slope) || !std::isfinite(h.intercept) || h.slope == 0)
      return badInput(h.name + ": RescaleSlope or RescaleIntercept is not a usable number");
    for (double v : h.position)
      if (!std::isfinite(v)) return badInput(h.name + ": ImagePositionPatient is not finite");
    for (double v : h.orientation)
      if (!std::isfinite(v)) return badInput(h.name + ": ImageOrientationPatient is not finite");
    // Checked before the volume is allocated: Rows = Columns = 65535 in a small file is a lie.
    const int64_t need = h.rows * h.columns * (h.dicom.unsignedShort(kBitsAllocated, 16) / 8);
    if (h.dicom.nativePixels() && h.dicom.pixelLength < need)
      return badInput(h.name + ": pixel data is truncated (" + std::to_string(h.dicom.pixelLength) + " of " +
                      std::to_string(need) + " bytes for " + std::to_string(h.columns) + " x " + std::to_string(h.rows) + ")");
  }
  std::sort(headers.begin(), headers.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  const FileHeader& first = headers.front();
  for (const auto& h : headers) {
    const std::string& name = h.name;
    if (h.rows != first.rows || h.columns != first.columns)
      return badInput("mixed series: " + name + " is " + std::to_string(h.columns) + "x" + std::to_string(h.rows) +
                      ", " + first.name + " is " + std::to_string(first.columns) +
                      "x" + std::to_string(first.rows));
    if (headers.size() > 1 && !h.hasPosition) return badInput(name + " has no ImagePositionPatient: cannot order the series");
  }
  Vec3 row{1, 0, 0}, col{0, 1, 0};
  if (first.orientation.size() == 6) {
    row = {first.orientation[0], first.orientation[1], first.orientation[2]};
    col = {first.orientation[3], first.orientation[4], first.orientation[5]};
  }
  for (const auto& h : headers) {
    if (h.orientation.size() != first.orientation.size()) return badInput("mixed series: orientations differ");
    for (size_t i = 0; i < h.orientation.size(); ++i)
      if (std::abs(h.orientation[i] - first.orientation[i]) > 1e-3)
        return badInput("mixed series: " + h.name + " has another ImageOrientationPatient");
  }
  const Vec3 normal = cross(row, col);
  auto along = [&](const FileHeader& h) { return h.position[0] * normal[0] + h.position[1] * normal[1] + h.position[2] * normal[2]; };
  std::stable_sort(headers.begin(), headers.end(), [&](const auto& a, const auto& b) { return along(a) < along(b); });
  for (size_t i = 1; i < headers.size(); ++i)
    if (std::abs(along(headers[i]) - along(headers[i - 1])) < 1e-4)
      return badInput("mixed series: " + headers[i - 1].name + " and " +
                      headers[i].name + " share one slice position");

  Scan scan;
  ScanInfo& info = scan.info;
  const DicomHeader& f0 = headers.front().dicom;
  info.source = source;
  info.format = headers.size() > 1 ? "DICOM series" : "DICOM file";
  info.seriesUid = f0.text(kSeriesUid);
  info.seriesDescription = f0.text(kSeriesDescription);
  info.modality = f0.text(kModality);
  info.manufacturer = f0.text(kManufacturer);
  info.model = f0.text(kModel);
  info.scanOptions = f0.text(kScanOptions);
  info.kvp = f0.number(kKvp, 0);
  info.tubeCurrentMa = f0.number(kTubeCurrent, 0);
  info.exposureMas = f0.number(kExposure, 0);
  info.sliceThicknessMm = f0.number(kThickness, 0);
  const auto ps = f0.numbers(kPixelSpacing);  // DICOM order: row spacing (y), column spacing (x)
  if (!f0.text(kPixelSpacing).empty() && ps.size() != 2)
    return badInput(first.name + ": PixelSpacing '" + f0.text(kPixelSpacing) + "' is not two numbers");
  info.pixelSpacingMm[0] = ps.size() == 2 ? ps[1] : 1.0;
  info.pixelSpacingMm[1] = ps.size() == 2 ? ps[0] : 1.0;
  info.rows = first.rows;
  info.columns = first.columns;
  info.slices = int64_t(headers.size());
  info.bitsAllocated = f0.unsignedShort(kBitsAllocated, 0);
  info.bitsStored = f0.unsignedShort(kBitsStored, 0);
  info.rescaleSlope = first.slope;
  info.rescaleIntercept = first.intercept;
  for (const auto& h : headers) {
    info.sliceFiles.push_back(h.name);
    info.slicePositionsMm.push_back(along(h));
  }
  std::vector<double> gaps;
  for (size_t i = 1; i < headers.size(); ++i) gaps.push_back(info.slicePositionsMm[i] - info.slicePositionsMm[i - 1]);
  double spacing = info.sliceThicknessMm > 0 ? info.sliceThicknessMm : 1.0;
  if (!gaps.empty()) spacing = medianInPlace(gaps);
  info.sliceSpacingMm = spacing;

  Geometry& g = scan.volume.geom;
  g.dims = {first.columns, first.rows, int64_t(headers.size())};
  g.spacing = {info.pixelSpacingMm[0], info.pixelSpacingMm[1], spacing};
  g.origin = first.position;
  for (int r = 0; r < 3; ++r) {
    g.direction[r][0] = row[r];
    g.direction[r][1] = col[r];
    g.direction[r][2] = normal[r];
  }
  if (auto st = checkGeometry(g, source); !st) return st.error();
  if (auto st = checkDataSize(source, g.voxelCount(), 2); !st) return st.error();
  if (ctx.cancelled()) return cancelledError();
  scan.volume.data.resize(size_t(g.voxelCount()));
  const int64_t sliceVoxels = g.dims[0] * g.dims[1];
  std::mutex errorMutex;
  std::string firstError;
  std::atomic<int64_t> done{0};
  parallelFor(0, int64_t(headers.size()), [&](int64_t k) {
    if (ctx.cancelled()) return;
    if (auto st = readPixels(headers[k], scan.volume.data.data() + k * sliceVoxels); !st) {
      std::lock_guard lock(errorMutex);
      if (firstError.empty()) firstError = st.error().message;
    }
    ctx.progress(double(++done) / double(headers.size()), "reading DICOM");
  });
  if (ctx.cancelled()) return cancelledError();
  if (!firstError.empty()) return badInput(firstError);
  info.memoryBytes = scan.volume.bytes();
  return scan;
}

}  // namespace osteo::io
