#include "io/DicomReader.h"

#include <gdcmDirectory.h>
#include <gdcmImageReader.h>
#include <gdcmScanner.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "base/Parallel.h"

namespace osteo::io {
namespace {

namespace fs = std::filesystem;

const gdcm::Tag kSeriesUid(0x0020, 0x000e), kSeriesDescription(0x0008, 0x103e), kModality(0x0008, 0x0060),
    kManufacturer(0x0008, 0x0070), kModel(0x0008, 0x1090), kKvp(0x0018, 0x0060), kTubeCurrent(0x0018, 0x1151),
    kExposure(0x0018, 0x1152), kScanOptions(0x0018, 0x0022), kThickness(0x0018, 0x0050),
    kPixelSpacing(0x0028, 0x0030), kRows(0x0028, 0x0010), kColumns(0x0028, 0x0011), kBitsAllocated(0x0028, 0x0100),
    kBitsStored(0x0028, 0x0101), kIntercept(0x0028, 0x1052), kSlope(0x0028, 0x1053), kPosition(0x0020, 0x0032),
    kOrientation(0x0020, 0x0037), kInstance(0x0020, 0x0013), kSamples(0x0028, 0x0002);

std::string trimmed(const char* s) {
  if (!s) return {};
  std::string v(s);
  while (!v.empty() && (v.back() == ' ' || v.back() == '\0')) v.pop_back();
  while (!v.empty() && v.front() == ' ') v.erase(v.begin());
  return v;
}

std::vector<double> numbers(const char* s) {
  std::vector<double> out;
  std::stringstream in(trimmed(s));
  std::string item;
  while (std::getline(in, item, '\\')) {
    try {
      out.push_back(std::stod(item));
    } catch (...) {
      return {};
    }
  }
  return out;
}

double number(const char* s, double fallback = 0) {
  auto v = numbers(s);
  return v.empty() ? fallback : v[0];
}

struct FileHeader {
  std::string path;
  Vec3 position{0, 0, 0};
  bool hasPosition = false;
  std::vector<double> orientation;
  int64_t rows = 0, columns = 0;
  double slope = 1, intercept = 0;
};

gdcm::Scanner scanHeaders(const std::vector<std::string>& files) {
  gdcm::Scanner s;
  for (const auto& t : {kSeriesUid, kSeriesDescription, kModality, kManufacturer, kModel, kKvp, kTubeCurrent,
                        kExposure, kScanOptions, kThickness, kPixelSpacing, kRows, kColumns, kBitsAllocated,
                        kBitsStored, kIntercept, kSlope, kPosition, kOrientation, kInstance, kSamples})
    s.AddTag(t);
  s.Scan(files);
  return s;
}

std::vector<std::string> folderFiles(const std::string& folder) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.is_regular_file()) files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Reads one file's pixels into `dst` (rows x columns int16 HU).
Status readPixels(const FileHeader& h, int16_t* dst) {
  const std::string name = fs::path(h.path).filename().string();
  gdcm::ImageReader reader;
  reader.SetFileName(h.path.c_str());
  if (!reader.Read()) return badInput("cannot read DICOM image " + name + " (truncated or not an image)");
  const gdcm::Image& img = reader.GetImage();
  if (img.GetColumns() != h.columns || img.GetRows() != h.rows)
    return badInput(name + ": pixel data is " + std::to_string(img.GetColumns()) + "x" + std::to_string(img.GetRows()) +
                    ", header says " + std::to_string(h.columns) + "x" + std::to_string(h.rows));
  const gdcm::PixelFormat pf = img.GetPixelFormat();
  if (pf.GetSamplesPerPixel() != 1) return badInput(name + ": colour images are not CT scans");
  std::vector<char> buf(img.GetBufferLength());
  if (!img.GetBuffer(buf.data())) return badInput(name + ": pixel data is truncated or cannot be decoded");
  const int64_t n = h.rows * h.columns;
  auto store = [&](auto* src) {
    for (int64_t i = 0; i < n; ++i) {
      const double hu = std::round(double(src[i]) * h.slope + h.intercept);
      dst[i] = int16_t(std::clamp(hu, -32768.0, 32767.0));
    }
  };
  const int64_t need = n * pf.GetPixelSize();
  if (int64_t(buf.size()) < need) return badInput(name + ": pixel data is truncated");
  switch (pf.GetScalarType()) {
    case gdcm::PixelFormat::INT8: store(reinterpret_cast<const int8_t*>(buf.data())); break;
    case gdcm::PixelFormat::UINT8: store(reinterpret_cast<const uint8_t*>(buf.data())); break;
    case gdcm::PixelFormat::INT16: store(reinterpret_cast<const int16_t*>(buf.data())); break;
    case gdcm::PixelFormat::UINT16: store(reinterpret_cast<const uint16_t*>(buf.data())); break;
    case gdcm::PixelFormat::INT32: store(reinterpret_cast<const int32_t*>(buf.data())); break;
    case gdcm::PixelFormat::UINT32: store(reinterpret_cast<const uint32_t*>(buf.data())); break;
    default: return badInput(name + ": unsupported pixel type " + std::string(pf.GetScalarTypeAsString()));
  }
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
  const auto files = folderFiles(folder);
  gdcm::Scanner s = scanHeaders(files);
  std::map<std::string, DicomSeriesSummary> bySeries;
  for (const auto& f : files) {
    if (!s.IsKey(f.c_str())) continue;
    const std::string uid = trimmed(s.GetValue(f.c_str(), kSeriesUid));
    auto& e = bySeries[uid];
    e.uid = uid;
    e.description = trimmed(s.GetValue(f.c_str(), kSeriesDescription));
    e.modality = trimmed(s.GetValue(f.c_str(), kModality));
    ++e.files;
  }
  std::vector<DicomSeriesSummary> out;
  for (auto& [uid, e] : bySeries) out.push_back(e);
  return out;
}

Result<Scan> readDicomFiles(const std::vector<std::string>& files, const std::string& seriesUid,
                            const std::string& source, TaskContext& ctx) {
  gdcm::Scanner s = scanHeaders(files);
  std::vector<std::string> dicom;
  std::map<std::string, int> series;
  for (const auto& f : files) {
    if (!s.IsKey(f.c_str())) {
      if (looksLikeDicom(f)) return badInput("cannot read DICOM file " + fs::path(f).filename().string() + " (truncated or corrupt)");
      continue;
    }
    {
      const std::string uid = trimmed(s.GetValue(f.c_str(), kSeriesUid));
      ++series[uid];
      if (seriesUid.empty() || uid == seriesUid) dicom.push_back(f);
    }
  }
  if (series.empty()) return badInput("no DICOM files in " + source);
  if (seriesUid.empty() && series.size() > 1) {
    std::string list;
    for (const auto& [uid, n] : series) list += " " + uid + " (" + std::to_string(n) + " files)";
    return badInput(source + " holds " + std::to_string(series.size()) + " series; pick one by SeriesInstanceUID:" + list);
  }
  if (dicom.empty()) return badInput("series " + seriesUid + " is not in " + source);

  std::vector<FileHeader> headers;
  for (const auto& f : dicom) {
    FileHeader h;
    h.path = f;
    const auto pos = numbers(s.GetValue(f.c_str(), kPosition));
    h.hasPosition = pos.size() == 3;
    if (h.hasPosition) h.position = {pos[0], pos[1], pos[2]};
    h.orientation = numbers(s.GetValue(f.c_str(), kOrientation));
    h.rows = int64_t(number(s.GetValue(f.c_str(), kRows)));
    h.columns = int64_t(number(s.GetValue(f.c_str(), kColumns)));
    h.slope = number(s.GetValue(f.c_str(), kSlope), 1);
    h.intercept = number(s.GetValue(f.c_str(), kIntercept), 0);
    if (h.rows <= 0 || h.columns <= 0)
      return badInput(fs::path(f).filename().string() + " has no image (Rows/Columns missing)");
    headers.push_back(h);
  }
  const FileHeader& first = headers.front();
  for (const auto& h : headers) {
    const std::string name = fs::path(h.path).filename().string();
    if (h.rows != first.rows || h.columns != first.columns)
      return badInput("mixed series: " + name + " is " + std::to_string(h.columns) + "x" + std::to_string(h.rows) +
                      ", " + fs::path(first.path).filename().string() + " is " + std::to_string(first.columns) +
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
        return badInput("mixed series: " + fs::path(h.path).filename().string() + " has another ImageOrientationPatient");
  }
  const Vec3 normal = cross(row, col);
  auto along = [&](const FileHeader& h) { return h.position[0] * normal[0] + h.position[1] * normal[1] + h.position[2] * normal[2]; };
  std::stable_sort(headers.begin(), headers.end(), [&](const auto& a, const auto& b) { return along(a) < along(b); });
  for (size_t i = 1; i < headers.size(); ++i)
    if (std::abs(along(headers[i]) - along(headers[i - 1])) < 1e-4)
      return badInput("mixed series: " + fs::path(headers[i - 1].path).filename().string() + " and " +
                      fs::path(headers[i].path).filename().string() + " share one slice position");

  Scan scan;
  ScanInfo& info = scan.info;
  const char* f0 = first.path.c_str();
  info.source = source;
  info.format = headers.size() > 1 ? "DICOM series" : "DICOM file";
  info.seriesUid = trimmed(s.GetValue(f0, kSeriesUid));
  info.seriesDescription = trimmed(s.GetValue(f0, kSeriesDescription));
  info.modality = trimmed(s.GetValue(f0, kModality));
  info.manufacturer = trimmed(s.GetValue(f0, kManufacturer));
  info.model = trimmed(s.GetValue(f0, kModel));
  info.scanOptions = trimmed(s.GetValue(f0, kScanOptions));
  info.kvp = number(s.GetValue(f0, kKvp));
  info.tubeCurrentMa = number(s.GetValue(f0, kTubeCurrent));
  info.exposureMas = number(s.GetValue(f0, kExposure));
  info.sliceThicknessMm = number(s.GetValue(f0, kThickness));
  const auto ps = numbers(s.GetValue(f0, kPixelSpacing));  // DICOM order: row spacing (y), column spacing (x)
  info.pixelSpacingMm[0] = ps.size() == 2 ? ps[1] : 1.0;
  info.pixelSpacingMm[1] = ps.size() == 2 ? ps[0] : 1.0;
  info.rows = first.rows;
  info.columns = first.columns;
  info.slices = int64_t(headers.size());
  info.bitsAllocated = int(number(s.GetValue(f0, kBitsAllocated)));
  info.bitsStored = int(number(s.GetValue(f0, kBitsStored)));
  info.rescaleSlope = first.slope;
  info.rescaleIntercept = first.intercept;
  for (const auto& h : headers) {
    info.sliceFiles.push_back(fs::path(h.path).filename().string());
    info.slicePositionsMm.push_back(along(h));
  }
  std::vector<double> gaps;
  for (size_t i = 1; i < headers.size(); ++i) gaps.push_back(info.slicePositionsMm[i] - info.slicePositionsMm[i - 1]);
  double spacing = info.sliceThicknessMm > 0 ? info.sliceThicknessMm : 1.0;
  if (!gaps.empty()) {
    std::vector<double> sorted = gaps;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    spacing = sorted[sorted.size() / 2];
  }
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
