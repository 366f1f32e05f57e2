#include "io/HeaderCheck.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "base/Memory.h"
#include "base/Numbers.h"

namespace osteo::io {
namespace {

namespace fs = std::filesystem;

// The start of a text header (MetaImage, NRRD), to learn whether its data is compressed.
std::string headStart(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string text(4096, '\0');
  in.read(text.data(), std::streamsize(text.size()));
  text.resize(size_t(in.gcount()));
  return text;
}

// A spacing must be a finite number > 0; the problem, or "".
std::string spacingProblem(const std::string& path, int axis, double s) {
  if (std::isfinite(s) && s > 0) return {};
  return path + ": voxel spacing along axis " + std::to_string(axis) + " is " + std::to_string(s) +
         " (it must be a finite number > 0)";
}

// Deflate expands at most about 1032:1; the margin covers the container's own headers.
constexpr double kMaxInflation = 1100;

// The uncompressed length a gzip file records in its last four bytes (modulo 2^32).
bool gzipLength(const std::string& path, uint32_t& length) {
  std::ifstream in(path, std::ios::binary);
  unsigned char magic[2] = {0, 0};
  in.read(reinterpret_cast<char*>(magic), 2);
  if (!in || magic[0] != 0x1f || magic[1] != 0x8b) return false;
  in.seekg(-4, std::ios::end);
  unsigned char t[4];
  in.read(reinterpret_cast<char*>(t), 4);
  if (!in) return false;
  length = uint32_t(t[0]) | uint32_t(t[1]) << 8 | uint32_t(t[2]) << 16 | uint32_t(t[3]) << 24;
  return true;
}

// The voxels' bytes against what the file can hold: only formats whose voxels follow the header in
// the same file (detached data is ITK's to check).
Status checkAgainstFile(const std::string& path, double bytes) {
  const bool nrrd = path.ends_with(".nrrd"), mha = path.ends_with(".mha");
  if (!nrrd && !mha) return ok();
  const std::string head = headStart(path);
  if (head.find("ElementDataFile = LOCAL") == std::string::npos && mha) return ok();
  if (nrrd && head.find("data file:") != std::string::npos) return ok();
  const bool compressed = mha ? head.find("CompressedData = True") != std::string::npos
                              : head.find("encoding: gzip") != std::string::npos || head.find("encoding: gz") != std::string::npos;
  std::error_code ec;
  const double fileBytes = double(fs::file_size(path, ec));
  if (bytes > (compressed ? kMaxInflation : 1.0) * fileBytes)
    return badInput(path + ": the header claims " + sizeText(bytes) + " of voxels but the file is only " + sizeText(fileBytes) +
                    " long (truncated, or a header that lies)");
  return ok();
}

}  // namespace

Status checkRegularFile(const std::string& path) {
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return badInput("no such file: " + path);
  if (!fs::is_regular_file(st)) return badInput(path + " is not a regular file (a folder, FIFO or device)");
  return ok();
}

Status checkNiftiHeader(const std::string& path) {
  const auto gz = std::unique_ptr<gzFile_s, int (*)(gzFile)>(gzopen(path.c_str(), "rb"), gzclose);
  if (!gz) return badInput("cannot open " + path);
  unsigned char h[348];
  if (gzread(gz.get(), h, sizeof h) != int(sizeof h)) return badInput(path + ": shorter than a NIfTI-1 header");
  int32_t size;
  std::memcpy(&size, h, 4);
  const bool swapped = size != 348;
  auto get = [&](size_t at, size_t n, void* out) {
    unsigned char b[8];
    std::memcpy(b, h + at, n);
    if (swapped)
      for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    std::memcpy(out, b, n);
  };
  get(0, 4, &size);
  if (size != 348) return badInput(path + ": not a NIfTI-1 file (sizeof_hdr " + std::to_string(size) + ")");
  auto i16 = [&](size_t at) { int16_t v; get(at, 2, &v); return v; };
  auto f32 = [&](size_t at) { float v; get(at, 4, &v); return double(v); };
  const int16_t ndim = i16(40);
  if (ndim < 1 || ndim > 7) return badInput(path + ": dim[0] = " + std::to_string(ndim) + " is not 1..7");
  double voxels = 1;  // up to 32767^7: no integer holds it
  for (int a = 1; a <= ndim; ++a) {
    const int16_t d = i16(40 + 2 * size_t(a));
    if (d < 1) return badInput(path + ": dimension " + std::to_string(a) + " is " + std::to_string(d));
    voxels *= d;
  }
  for (int a = 1; a <= std::min<int>(ndim, 3); ++a)
    if (auto p = spacingProblem(path, a - 1, f32(76 + 4 * size_t(a))); !p.empty()) return badInput(p);
  const double voxOffset = f32(108), slope = f32(112), inter = f32(116);
  if (!std::isfinite(slope) || !std::isfinite(inter)) return badInput(path + ": scl_slope or scl_inter is not finite");
  const bool single = std::memcmp(h + 344, "n+1", 4) == 0, nifti = single || std::memcmp(h + 344, "ni1", 4) == 0;
  if (nifti && i16(252) > 0)  // an Analyze 7.5 header has other fields there
    for (size_t at = 256; at < 280; at += 4)
      if (!std::isfinite(f32(at))) return badInput(path + ": the qform (quaternion or offset) is not finite");
  if (nifti && i16(254) > 0)
    for (size_t at = 280; at < 328; at += 4)
      if (!std::isfinite(f32(at))) return badInput(path + ": the sform is not finite");
  if (!single) return ok();  // .hdr/.img pairs: ITK reads the image file
  if (!std::isfinite(voxOffset) || voxOffset < 348) return badInput(path + ": vox_offset " + std::to_string(voxOffset) + " is invalid");
  int16_t bitpix = i16(72);
  if (bitpix <= 0 || bitpix % 8) return badInput(path + ": bitpix " + std::to_string(bitpix) + " is invalid");
  const double total = voxOffset + voxels * double(bitpix / 8);
  uint32_t recorded = 0;
  std::error_code ec;
  const double fileBytes = double(fs::file_size(path, ec));
  if (gzipLength(path, recorded)) {
    if (total > kMaxInflation * fileBytes || (total < 4294967296.0 && double(recorded) != total))
      return badInput(path + ": the header claims " + sizeText(total) + " of data but the compressed file holds " +
                      sizeText(double(recorded)) + " (truncated, corrupt or a header that lies)");
  } else if (total > fileBytes) {
    return badInput(path + ": the header claims " + sizeText(total) + " but the file is only " + sizeText(fileBytes) +
                    " long (truncated, or a header that lies)");
  }
  return ok();
}

Status checkTextHeader(const std::string& path) {
  const bool nrrd = path.ends_with(".nrrd") || path.ends_with(".nhdr");
  const std::string sep = nrrd ? ":" : "=";
  const std::vector<std::string> keys = nrrd ? std::vector<std::string>{"sizes", "spacings", "space origin", "space directions"}
                                             : std::vector<std::string>{"DimSize", "ElementSpacing", "Offset", "Position", "Origin",
                                                                        "TransformMatrix", "Rotation", "Orientation"};
  std::istringstream in(headStart(path));
  for (std::string line; std::getline(in, line) && !(nrrd && line.empty());) {
    const size_t at = line.find(sep);
    if (at == std::string::npos) continue;
    std::string key = line.substr(0, at);
    while (!key.empty() && key.back() == ' ') key.pop_back();
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) continue;
    std::string values = line.substr(at + 1);
    for (char& c : values)
      if (c == '(' || c == ')' || c == ',') c = ' ';
    std::istringstream words(values);
    for (std::string w; words >> w;) {
      if (nrrd && key == "space directions" && w == "none") continue;
      auto v = parseNumber(w, path + ": " + key);
      if (!v) return v.error();
      if ((key == "spacings" || key == "ElementSpacing") && *v <= 0)
        return badInput(path + ": " + key + " " + w + " is not a spacing > 0");
    }
  }
  return ok();
}

Status checkGeometry(const Geometry& g, const std::string& path) {
  for (int a = 0; a < 3; ++a) {
    if (auto p = spacingProblem(path, a, g.spacing[a]); !p.empty()) return badInput(p);
    if (!std::isfinite(g.origin[a])) return badInput(path + ": the origin is not finite");
  }
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) {
      double dotp = 0;
      for (int r = 0; r < 3; ++r) {
        if (!std::isfinite(g.direction[r][c])) return badInput(path + ": the direction matrix is not finite");
        dotp += g.direction[r][c] * g.direction[r][d];
      }
      if (std::abs(dotp - (c == d ? 1.0 : 0.0)) > 1e-3)
        return badInput(path + ": the direction matrix is not orthonormal");
    }
  return ok();
}

Status checkDataSize(const std::string& path, int64_t voxels, int componentBytes) {
  const double bytes = double(voxels) * double(componentBytes);
  if (auto s = checkAgainstFile(path, bytes); !s) return s;
  const int64_t free = availableBytes();
  if (free > 0 && bytes > double(free))
    return badInput(path + ": the scan needs " + sizeText(bytes) + " and this machine has " + sizeText(double(free)) +
                    " free; crop it or use a machine with more memory");
  return ok();
}

}  // namespace osteo::io
