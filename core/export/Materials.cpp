#include "export/Materials.h"

#include <algorithm>
#include <cmath>

#include "base/ParamsJson.h"
#include "image/Interpolate.h"

namespace osteo::exporter {
namespace {

double sampleHu(const image::ScanVolume& scan, const Vec3& world) {
  return image::trilinearAt(scan, scan.geom.toIndex(world));
}

// More than a voxel off the scan's grid: sampling there would give the HU of the scan's edge.
bool offScan(const image::ScanVolume& scan, const Vec3& world) {
  const Vec3 ix = scan.geom.toIndex(world);
  bool off = false;
  for (int a = 0; a < 3; ++a) off |= !(ix[a] >= -1 && ix[a] <= double(scan.geom.dims[a]));
  return off;
}

Status refuseOffScan(int64_t outside, int64_t total, const char* what) {
  // Sampling a scan the mesh does not lie in would give every element the HU of the scan's edge.
  if (double(outside) > 0.01 * double(total))
    return badInput("HU-mapped materials: " + std::to_string(outside) + " of " + std::to_string(total) + " " + what +
                    " lie outside the scan; the scan and the label map are not of the same patient position");
  return ok();
}

}  // namespace

Status checkScanCovers(const image::ScanVolume& scan, const image::LabelVolume& labels, uint8_t label) {
  int64_t outside = 0, total = 0;
  const Index3& d = labels.geom.dims;
  for (int64_t k = 0; k < d[2]; ++k)
    for (int64_t j = 0; j < d[1]; ++j)
      for (int64_t i = 0; i < d[0]; ++i) {
        const uint8_t v = labels.at(i, j, k);
        if (v == 0 || (label != 0 && v != label)) continue;
        ++total;
        outside += offScan(scan, labels.geom.toWorld({double(i), double(j), double(k)}));
      }
  return refuseOffScan(outside, total, "labelled voxels");
}

Result<MaterialAssignment> assignMaterials(const volmesh::TetMesh& m, const MaterialParams& p,
                                           const image::ScanVolume* scan) {
  if (auto s = osteo::validate(p); !s) return s.error();
  MaterialAssignment a;
  a.poisson = p.poisson;
  if (p.mode == MaterialMode::Homogeneous) {  // one card per bone (region), all with the same E
    std::vector<int32_t> regions = m.region;
    std::sort(regions.begin(), regions.end());
    regions.erase(std::unique(regions.begin(), regions.end()), regions.end());
    if (regions.empty()) regions = {0};
    a.youngMpa.assign(regions.size(), p.youngMpa);
    a.material.assign(m.tets.size(), 0);
    for (size_t t = 0; t < m.tets.size() && t < m.region.size(); ++t)
      a.material[t] = int32_t(std::lower_bound(regions.begin(), regions.end(), m.region[t]) - regions.begin());
    return a;
  }
  if (!scan || scan->empty()) return badInput("HU-mapped materials need the scan (--scan)");
  std::vector<double> e(m.tets.size());
  int64_t outside = 0;  // centroids off the scan's grid by more than a voxel
  for (size_t t = 0; t < m.tets.size(); ++t) {
    Vec3 c{0, 0, 0};
    for (int32_t v : m.tets[t])
      for (int k = 0; k < 3; ++k) c[k] += m.points[v][k] / 4;
    outside += offScan(*scan, c);
    const double rho = p.densityA + p.densityB * sampleHu(*scan, c);
    e[t] = std::max(p.minYoungMpa, rho > 0 ? p.modulusC * std::pow(rho, p.modulusD) : 0.0);
  }
  if (auto st = refuseOffScan(outside, int64_t(m.tets.size()), "elements"); !st) return st.error();
  const auto [lo, hi] = std::minmax_element(e.begin(), e.end());
  const double width = (*hi - *lo) / p.bins;
  std::vector<double> sum(p.bins, 0);
  std::vector<int64_t> count(p.bins, 0);
  a.material.resize(e.size());
  for (size_t t = 0; t < e.size(); ++t) {
    const int b = width > 0 ? std::min(p.bins - 1, int((e[t] - *lo) / width)) : 0;
    a.material[t] = b;
    sum[b] += e[t];
    ++count[b];
  }
  // Drop empty bins and renumber, so every card is used.
  std::vector<int32_t> remap(p.bins, -1);
  for (int b = 0; b < p.bins; ++b)
    if (count[b]) {
      remap[b] = int32_t(a.youngMpa.size());
      a.youngMpa.push_back(sum[b] / double(count[b]));
    }
  for (auto& mat : a.material) mat = remap[mat];
  return a;
}

}  // namespace osteo::exporter
