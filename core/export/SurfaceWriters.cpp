#include "export/SurfaceWriters.h"

#include <cmath>
#include <cstring>
#include <fstream>

#include "base/AtomicFile.h"
#include "base/VecMath.h"

namespace osteo::exporter {
namespace {

Vec3 unitNormal(const surface::Surface& s, const surface::Triangle& t) {
  Vec3 n = surface::triangleNormal(s, t);
  const double l = norm(n);
  if (l > 0)
    for (double& x : n) x /= l;
  return n;
}

}  // namespace

// STL has no room for the provenance record: the binary header names the program and libraries.
Status writeStl(const surface::Surface& s, const std::string& path, bool binary, const Provenance&) {
  if (s.empty()) return badInput("cannot write an empty surface to " + path);
  return writeAtomically(path, [&](const std::string& tmp) -> Status {
    std::ofstream out(tmp, std::ios::binary);
    if (binary) {
      char header[80] = {};
      const std::string h = std::string("OsteoMesh ") + OSTEO_VERSION + " " + libraryVersions();
      std::memcpy(header, h.data(), std::min<size_t>(h.size(), 80));
      out.write(header, 80);
      const uint32_t n = uint32_t(s.triangles.size());
      out.write(reinterpret_cast<const char*>(&n), 4);
      for (const auto& t : s.triangles) {
        float rec[12];
        const Vec3 nn = unitNormal(s, t);
        for (int a = 0; a < 3; ++a) rec[a] = float(nn[a]);
        for (int v = 0; v < 3; ++v)
          for (int a = 0; a < 3; ++a) rec[3 + 3 * v + a] = float(s.points[t[v]][a]);
        out.write(reinterpret_cast<const char*>(rec), sizeof rec);
        const uint16_t attr = 0;
        out.write(reinterpret_cast<const char*>(&attr), 2);
      }
    } else {
      // ASCII STL has no comment syntax; the provenance goes in the solid's name line.
      out << "solid osteomesh " << OSTEO_VERSION << " (" << libraryVersions() << ")\n";
      out.precision(9);
      for (const auto& t : s.triangles) {
        const Vec3 nn = unitNormal(s, t);
        out << " facet normal " << nn[0] << ' ' << nn[1] << ' ' << nn[2] << "\n  outer loop\n";
        for (int v = 0; v < 3; ++v)
          out << "   vertex " << s.points[t[v]][0] << ' ' << s.points[t[v]][1] << ' ' << s.points[t[v]][2] << "\n";
        out << "  endloop\n endfacet\n";
      }
      out << "endsolid osteomesh\n";
    }
    return out.flush() ? ok() : ioError("cannot write " + path);
  });
}

Status writePly(const surface::Surface& s, const std::string& path, const Provenance& p) {
  if (s.empty()) return badInput("cannot write an empty surface to " + path);
  return writeAtomically(path, [&](const std::string& tmp) -> Status {
    std::ofstream out(tmp);
    out << "ply\nformat ascii 1.0\n" << provenanceComment(p, "comment ");
    out << "element vertex " << s.points.size() << "\nproperty double x\nproperty double y\nproperty double z\n";
    out << "element face " << s.triangles.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
    out.precision(12);
    for (const auto& v : s.points) out << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
    for (const auto& t : s.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
    return out.flush() ? ok() : ioError("cannot write " + path);
  });
}

Status writeObj(const surface::Surface& s, const std::string& path, const Provenance& p) {
  if (s.empty()) return badInput("cannot write an empty surface to " + path);
  return writeAtomically(path, [&](const std::string& tmp) -> Status {
    std::ofstream out(tmp);
    out << provenanceComment(p, "# ");
    out.precision(12);
    for (const auto& v : s.points) out << "v " << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
    for (const auto& t : s.triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
    return out.flush() ? ok() : ioError("cannot write " + path);
  });
}

}  // namespace osteo::exporter
