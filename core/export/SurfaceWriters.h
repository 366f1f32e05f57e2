#pragma once
// Surface files: STL (binary or ASCII), PLY (ASCII) and OBJ, with the provenance in the header
// (the 80-byte header of binary STL holds a short form).
#include <string>

#include "base/Result.h"
#include "export/Provenance.h"
#include "surface/Surface.h"

namespace osteo::exporter {

Status writeStl(const surface::Surface& s, const std::string& path, bool binary, const Provenance& p);
Status writePly(const surface::Surface& s, const std::string& path, const Provenance& p);
Status writeObj(const surface::Surface& s, const std::string& path, const Provenance& p);

}  // namespace osteo::exporter
