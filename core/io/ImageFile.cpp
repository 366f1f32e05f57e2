#include "io/ImageFile.h"

#include "base/AtomicFile.h"
#include "io/HeaderCheck.h"
#include "io/ObliqueNifti.h"

// itkImageFileReader.h pulls in the IO factory registration that ITK_USE_FILE configures.
#include <itkImageFileReader.h>
#include <itkImageIOFactory.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <type_traits>

namespace osteo::io {
namespace {

namespace fs = std::filesystem;
using itk::IOComponentEnum;

std::string formatName(const std::string& path) {
  if (path.ends_with(".nii") || path.ends_with(".nii.gz")) return "NIfTI";
  if (path.ends_with(".hdr") || path.ends_with(".img")) return "Analyze";
  if (path.ends_with(".nrrd") || path.ends_with(".nhdr")) return "NRRD";
  if (path.ends_with(".mha") || path.ends_with(".mhd")) return "MetaImage";
  return "";
}

template <class T>
IOComponentEnum componentOf() {
  if constexpr (std::is_same_v<T, uint8_t>) return IOComponentEnum::UCHAR;
  else if constexpr (std::is_same_v<T, int16_t>) return IOComponentEnum::SHORT;
  else if constexpr (std::is_same_v<T, uint16_t>) return IOComponentEnum::USHORT;
  else return IOComponentEnum::FLOAT;
}

Geometry geometryOf(const itk::ImageIOBase& io) {
  Geometry g;
  const unsigned n = std::min(3u, io.GetNumberOfDimensions());
  for (unsigned a = 0; a < n; ++a) {
    g.dims[a] = io.GetDimensions(a);
    g.spacing[a] = io.GetSpacing(a);
    g.origin[a] = io.GetOrigin(a);
    const auto dir = io.GetDirection(a);
    for (unsigned r = 0; r < n; ++r) g.direction[r][a] = dir[r];
  }
  for (unsigned a = n; a < 3; ++a) g.dims[a] = 1;
  return g;
}

Result<itk::ImageIOBase::Pointer> openForRead(const std::string& path) {
  if (auto s = checkRegularFile(path); !s) return s.error();
  if (formatName(path).empty()) return badInput("unknown image format: " + path);
  if (path.ends_with(".nii") || path.ends_with(".nii.gz") || path.ends_with(".hdr"))
    if (auto s = checkNiftiHeader(path); !s) return s.error();
  if (formatName(path) == "MetaImage" || formatName(path) == "NRRD")
    if (auto s = checkTextHeader(path); !s) return s.error();
  itk::ImageIOBase::Pointer io =
      itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  if (!io) return badInput("cannot read " + path + ": not a valid " + formatName(path) + " file");
  io->SetFileName(path);
  try {
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject& e) {
    return badInput("cannot read " + path + ": " + e.GetDescription());
  }
  if (io->GetNumberOfComponents() != 1) return badInput(path + " has vector or colour pixels; a scalar volume is needed");
  if (io->GetNumberOfDimensions() < 2 || io->GetNumberOfDimensions() > 4 ||
      (io->GetNumberOfDimensions() == 4 && io->GetDimensions(3) > 1))
    return badInput(path + " is not a 2D or 3D image");
  const Geometry g = geometryOf(*io);
  if (auto s = checkGeometry(g, path); !s) return s.error();
  if (auto s = checkDataSize(path, g.voxelCount(), int(io->GetComponentSize())); !s) return s.error();
  return io;
}

itk::ImageIORegion wholeRegion(const Geometry& g) {
  itk::ImageIORegion region(3);
  for (unsigned a = 0; a < 3; ++a) {
    region.SetIndex(a, 0);
    region.SetSize(a, size_t(g.dims[a]));
  }
  return region;
}

template <class T, class S>
Status convertInto(const S* src, size_t n, std::vector<T>& dst, const std::string& path) {
  dst.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const double v = double(src[i]);
    if (!std::isfinite(v)) return badInput(path + " holds NaN or infinite values (voxel " + std::to_string(i) + ")");
    if constexpr (std::is_integral_v<T>) {
      if (v < double(std::numeric_limits<T>::min()) || v > double(std::numeric_limits<T>::max()))
        return badInput(path + ": value " + std::to_string(v) + " does not fit the " + std::to_string(8 * sizeof(T)) +
                        "-bit volume type");
      dst[i] = T(std::lround(v));
    } else {
      dst[i] = T(v);
    }
  }
  return ok();
}

// ITK refuses a NIfTI sform a little off square when no qform is set; ObliqueNifti.h reads those.
bool obliqueRefusal(const Error& e, const std::string& path) {
  return formatName(path) == "NIfTI" && e.message.find("orthonormal") != std::string::npos;
}

}  // namespace

bool isImageFileName(const std::string& path) { return !formatName(path).empty(); }

Result<ImageFileHeader> readImageHeader(const std::string& path) {
  auto io = openForRead(path);
  if (!io && obliqueRefusal(io.error(), path)) {
    auto n = readObliqueNifti(path, true);
    if (!n) return n.error();
    return ImageFileHeader{n->geom, n->componentType, "NIfTI", n->bits};
  }
  if (!io) return io.error();
  ImageFileHeader h;
  h.geom = geometryOf(**io);
  h.componentType = itk::ImageIOBase::GetComponentTypeAsString((*io)->GetComponentType());
  h.format = formatName(path);
  h.bits = int(8 * (*io)->GetComponentSize());
  return h;
}

template <class T>
Result<image::Volume<T>> readImage(const std::string& path) {
  auto opened = openForRead(path);
  if (!opened && obliqueRefusal(opened.error(), path)) {
    auto n = readObliqueNifti(path);
    if (!n) return n.error();
    image::Volume<T> vol;
    vol.geom = n->geom;
    if (auto st = convertInto(n->values.data(), n->values.size(), vol.data, path); !st) return st.error();
    return vol;
  }
  if (!opened) return opened.error();
  itk::ImageIOBase& io = **opened;
  image::Volume<T> vol;
  vol.geom = geometryOf(io);
  const size_t n = size_t(vol.geom.voxelCount());
  io.SetIORegion(wholeRegion(vol.geom));
  auto read = [&](void* into) -> Status {
    try {
      io.Read(into);
    } catch (const itk::ExceptionObject& e) {
      return badInput("cannot read the voxels of " + path + ": " + e.GetDescription());
    }
    return ok();
  };
  // Voxels of the volume's own type (an int16 scan, a uint8 label map) are read straight into it:
  // no second copy of a whole scan (ITK's NIfTI reader already holds one while it reads).
  if (io.GetComponentType() == itk::ImageIOBase::MapPixelType<T>::CType && io.GetImageSizeInBytes() == n * sizeof(T)) {
    vol.data.resize(n);
    if (auto st = read(vol.data.data()); !st) return st.error();
    return vol;
  }
  std::vector<char> raw(io.GetImageSizeInBytes());
  if (auto st = read(raw.data()); !st) return st.error();
  Status st = ok();
  switch (io.GetComponentType()) {
    case IOComponentEnum::UCHAR: st = convertInto(reinterpret_cast<const uint8_t*>(raw.data()), n, vol.data, path); break;
    case IOComponentEnum::CHAR: st = convertInto(reinterpret_cast<const int8_t*>(raw.data()), n, vol.data, path); break;
    case IOComponentEnum::USHORT: st = convertInto(reinterpret_cast<const uint16_t*>(raw.data()), n, vol.data, path); break;
    case IOComponentEnum::SHORT: st = convertInto(reinterpret_cast<const int16_t*>(raw.data()), n, vol.data, path); break;
    case IOComponentEnum::UINT: st = convertInto(reinterpret_cast<const uint32_t*>(raw.data()), n, vol.data, path); break;
    case IOComponentEnum::INT: st = convertInto(reinterpret_cast<const int32_t*>(raw.data()), n, vol.data, path); break;
    case IOComponentEnum::FLOAT: st = convertInto(reinterpret_cast<const float*>(raw.data()), n, vol.data, path); break;
    case IOComponentEnum::DOUBLE: st = convertInto(reinterpret_cast<const double*>(raw.data()), n, vol.data, path); break;
    default: return badInput(path + ": unsupported voxel type " + itk::ImageIOBase::GetComponentTypeAsString(io.GetComponentType()));
  }
  if (!st) return st.error();
  return vol;
}

template <class T>
Status writeImage(const image::Volume<T>& vol, const std::string& path) {
  if (!(path.ends_with(".nii") || path.ends_with(".nii.gz") || path.ends_with(".nrrd") || path.ends_with(".mha")))
    return badInput("cannot write " + path + ": use .nii, .nii.gz, .nrrd or .mha");
  return writeAtomically(path, [&](const std::string& tmp) -> Status {
    itk::ImageIOBase::Pointer io =
        itk::ImageIOFactory::CreateImageIO(tmp.c_str(), itk::ImageIOFactory::IOFileModeEnum::WriteMode);
    if (!io) return ioError("no ITK writer for " + path);
    io->SetNumberOfDimensions(3);
    for (unsigned a = 0; a < 3; ++a) {
      io->SetDimensions(a, unsigned(vol.geom.dims[a]));
      io->SetSpacing(a, vol.geom.spacing[a]);
      io->SetOrigin(a, vol.geom.origin[a]);
      std::vector<double> dir3{vol.geom.direction[0][a], vol.geom.direction[1][a], vol.geom.direction[2][a]};
      io->SetDirection(a, dir3);
    }
    io->SetIORegion(wholeRegion(vol.geom));
    io->SetPixelType(itk::IOPixelEnum::SCALAR);
    io->SetComponentType(componentOf<T>());
    io->SetNumberOfComponents(1);
    io->SetUseCompression(!path.ends_with(".nii"));
    io->SetFileName(tmp);
    try {
      io->WriteImageInformation();
      io->Write(vol.data.data());
    } catch (const itk::ExceptionObject& e) {
      return ioError("cannot write " + path + ": " + e.GetDescription());
    }
    return ok();
  });
}

template Result<image::Volume<uint8_t>> readImage(const std::string&);
template Result<image::Volume<int16_t>> readImage(const std::string&);
template Result<image::Volume<uint16_t>> readImage(const std::string&);
template Result<image::Volume<float>> readImage(const std::string&);
template Status writeImage(const image::Volume<uint8_t>&, const std::string&);
template Status writeImage(const image::Volume<int16_t>&, const std::string&);
template Status writeImage(const image::Volume<uint16_t>&, const std::string&);
template Status writeImage(const image::Volume<float>&, const std::string&);

}  // namespace osteo::io
