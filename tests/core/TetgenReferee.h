#pragma once
// `tetgen -d` (Debian's tetgen command) as the referee of our self-intersection test: writes the
// surface as a .smesh and reads TetGen's verdict. One unused node off the surface's box keeps the
// box three-dimensional (TetGen asserts on flat input).
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>

#include "TempDir.h"
#include "surface/Surface.h"

namespace osteo::test {

// The number of intersecting face pairs tetgen -d reports (0: "No faces are intersecting"), or -1
// if it could not be run.
inline long tetgenIntersections(const surface::Surface& s, const TempDir& dir, const std::string& name = "s") {
  const std::string path = dir.file(name + ".smesh");
  {
    std::ofstream o(path);
    o.precision(17);
    Vec3 hi = s.points.empty() ? Vec3{0, 0, 0} : s.points[0];
    for (const auto& p : s.points)
      for (int a = 0; a < 3; ++a) hi[a] = std::max(hi[a], p[a]);
    o << s.points.size() + 1 << " 3 0 0\n";
    for (size_t i = 0; i < s.points.size(); ++i)
      o << i + 1 << ' ' << s.points[i][0] << ' ' << s.points[i][1] << ' ' << s.points[i][2] << '\n';
    o << s.points.size() + 1 << ' ' << hi[0] + 1 << ' ' << hi[1] + 1 << ' ' << hi[2] + 1 << '\n';
    o << s.triangles.size() << " 0\n";
    for (const auto& t : s.triangles) o << "3 " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
    o << "0\n0\n";
  }
  const auto r = runCommand("tetgen -d " + path);
  if (r.out.find("No faces are intersecting") != std::string::npos) return 0;
  const auto at = r.out.find("!! Found ");
  if (at == std::string::npos) return -1;
  return std::atol(r.out.c_str() + at + 9);
}

}  // namespace osteo::test
