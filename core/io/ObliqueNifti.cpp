#include "io/ObliqueNifti.h"

#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>

#include "base/VecMath.h"

namespace osteo::io {
namespace {

template <class T>
T field(const unsigned char* h, size_t at) {
  T v;
  std::memcpy(&v, h + at, sizeof v);
  return v;
}

struct Stored {
  int bytes = 0;
  bool integral = true;
  const char* name = "";
};
Stored storedType(int16_t datatype) {
  switch (datatype) {
    case 2: return {1, true, "unsigned_char"};
    case 256: return {1, true, "char"};
    case 4: return {2, true, "short"};
    case 512: return {2, true, "unsigned_short"};
    case 8: return {4, true, "int"};
    case 768: return {4, true, "unsigned_int"};
    case 16: return {4, false, "float"};
    case 64: return {8, false, "double"};
    default: return {};
  }
}

double valueAt(const unsigned char* p, int16_t datatype) {
  switch (datatype) {
    case 2: return *p;
    case 256: return field<int8_t>(p, 0);
    case 4: return field<int16_t>(p, 0);
    case 512: return field<uint16_t>(p, 0);
    case 8: return field<int32_t>(p, 0);
    case 768: return field<uint32_t>(p, 0);
    case 16: return field<float>(p, 0);
    default: return field<double>(p, 0);
  }
}

}  // namespace

Result<ObliqueNifti> readObliqueNifti(const std::string& path, bool headerOnly) {
  const auto gz = std::unique_ptr<gzFile_s, int (*)(gzFile)>(gzopen(path.c_str(), "rb"), gzclose);
  if (!gz) return badInput("cannot open " + path);
  unsigned char h[348];
  if (gzread(gz.get(), h, sizeof h) != int(sizeof h) || field<int32_t>(h, 0) != 348)
    return badInput(path + ": not a little-endian NIfTI-1 file");
  const auto dim = [&](int i) { return field<int16_t>(h, 40 + 2 * i); };
  if (dim(0) < 3 || dim(0) > 4 || (dim(0) == 4 && dim(4) > 1))
    return badInput(path + " is not a 3D image");
  ObliqueNifti out;
  for (int a = 0; a < 3; ++a) {
    if (dim(a + 1) < 1) return badInput(path + ": dimension " + std::to_string(a) + " is not positive");
    out.geom.dims[a] = dim(a + 1);
  }
  const int16_t datatype = field<int16_t>(h, 70);
  const Stored st = storedType(datatype);
  if (st.bytes == 0) return badInput(path + ": unsupported NIfTI datatype " + std::to_string(datatype));
  out.bits = 8 * st.bytes;
  out.componentType = st.name;
  out.integral = st.integral;
  if (field<int16_t>(h, 254) <= 0) return badInput(path + ": no sform to take the geometry from");
  double srow[3][4];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) srow[r][c] = field<float>(h, 280 + 16 * r + 4 * c);
  std::array<Vec3, 3> axis;
  for (int c = 0; c < 3; ++c) {
    axis[c] = {srow[0][c], srow[1][c], srow[2][c]};
    const double len = norm(axis[c]);
    if (!std::isfinite(len) || len <= 0) return badInput(path + ": the sform's axis " + std::to_string(c) + " is zero or not finite");
    out.geom.spacing[c] = len;
  }
  // NIfTI's sform maps to RAS; our world (as DICOM and ITK) is LPS: negate x and y.
  for (auto& a : axis) a = {-a[0], -a[1], a[2]};
  const Vec3 origin{-srow[0][3], -srow[1][3], srow[2][3]};
  for (double o : origin)
    if (!std::isfinite(o)) return badInput(path + ": the sform's origin is not finite");
  // Gram-Schmidt: the first axis kept, the others made square to it.
  for (int c = 0; c < 3; ++c) {
    for (int b = 0; b < c; ++b) {
      const double d = dot(axis[c], axis[b]);
      for (int k = 0; k < 3; ++k) axis[c][k] -= d * axis[b][k];
    }
    const double len = norm(axis[c]);
    if (len < 0.5 * out.geom.spacing[c]) return badInput(path + ": the sform's axes are far from square");
    for (double& x : axis[c]) x /= len;
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.geom.direction[r][c] = axis[c][r];
  out.geom.origin = origin;
  if (headerOnly) return out;
  const double voxOffset = field<float>(h, 108);
  if (!std::isfinite(voxOffset) || voxOffset < 348) return badInput(path + ": vox_offset is not a valid offset");
  const size_t n = size_t(out.geom.voxelCount());
  const size_t bytes = n * size_t(st.bytes);
  // A compressed file holds at most ~1000x its size; a plain one exactly its size.
  const auto fileSize = std::filesystem::file_size(path);
  if (double(bytes) + voxOffset > double(fileSize) * (gzdirect(gz.get()) ? 1.0 : 1032.0))
    return badInput(path + ": the header claims " + std::to_string(bytes) + " bytes of voxels, more than the file holds");
  if (gzseek(gz.get(), z_off_t(voxOffset), SEEK_SET) < 0) return badInput(path + ": truncated before its voxels");
  std::vector<unsigned char> raw(bytes);
  size_t got = 0;
  while (got < bytes) {
    const unsigned chunk = unsigned(std::min<size_t>(bytes - got, size_t(1) << 30));
    const int r = gzread(gz.get(), raw.data() + got, chunk);
    if (r <= 0) return badInput(path + ": truncated (" + std::to_string(got) + " of " + std::to_string(bytes) + " voxel bytes)");
    got += size_t(r);
  }
  double slope = field<float>(h, 112), inter = field<float>(h, 116);
  if (!std::isfinite(slope) || !std::isfinite(inter)) return badInput(path + ": scl_slope or scl_inter is not finite");
  if (slope == 0) {
    slope = 1;
    inter = 0;
  }
  out.integral = out.integral && slope == std::round(slope) && inter == std::round(inter);
  out.values.resize(n);
  for (size_t i = 0; i < n; ++i) out.values[i] = slope * valueAt(raw.data() + i * size_t(st.bytes), datatype) + inter;
  return out;
}

}  // namespace osteo::io
