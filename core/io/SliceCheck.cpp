#include "io/SliceCheck.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "base/Parallel.h"

namespace osteo::io {
namespace {

double meanAbsDiff(const image::ScanVolume& v, int64_t a, int64_t b) {
  const int64_t n = v.geom.dims[0] * v.geom.dims[1];
  const int16_t* pa = v.data.data() + a * n;
  const int16_t* pb = v.data.data() + b * n;
  int64_t s = 0;
  for (int64_t i = 0; i < n; ++i) s += std::abs(int(pa[i]) - int(pb[i]));
  return double(s) / double(n);
}

std::string fileOf(const ScanInfo& info, int64_t k) {
  return k < int64_t(info.sliceFiles.size()) ? info.sliceFiles[k] : "";
}

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

const char* toString(SliceIssueKind k) {
  switch (k) {
    case SliceIssueKind::Gap: return "gap";
    case SliceIssueKind::NonUniformSpacing: return "non-uniform spacing";
    case SliceIssueKind::Defective: return "defective slice";
  }
  return "";
}

void checkSlices(Scan& scan, const SliceCheckParams& p) {
  ScanInfo& info = scan.info;
  const auto& z = info.slicePositionsMm;
  const double h = info.sliceSpacingMm;
  for (size_t i = 1; i < z.size(); ++i) {
    const double step = z[i] - z[i - 1];
    if (step > p.gapFactor * h) {
      const int missing = int(std::lround(step / h)) - 1;
      info.issues.push_back({SliceIssueKind::Gap, int64_t(i), fileOf(info, i),
                             fmt("%.0f slice(s) missing: %.3f mm to the previous slice, spacing %.3f mm", missing, step, h) +
                                 " (after " + fileOf(info, i - 1) + ")"});
    } else if (std::abs(step - h) > p.spacingTolerance * h) {
      info.issues.push_back({SliceIssueKind::NonUniformSpacing, int64_t(i), fileOf(info, i),
                             fmt("%.3f mm to the previous slice, median spacing %.3f mm", step, h)});
    }
  }
  const auto& vol = scan.volume;
  const int64_t n = vol.geom.dims[2];
  if (n < 3) return;
  // adjacent[k] = |S_k - S_k+1|, skip[k] = |S_k - S_k+2|
  std::vector<double> adjacent(n - 1), skip(n - 2);
  parallelFor(0, n - 1, [&](int64_t k) {
    adjacent[k] = meanAbsDiff(vol, k, k + 1);
    if (k + 2 < n) skip[k] = meanAbsDiff(vol, k, k + 2);
  });
  auto report = [&](int64_t k, double score, double near) {
    info.issues.push_back({SliceIssueKind::Defective, k, fileOf(info, k),
                           fmt("differs from its neighbours by %.1f HU on average, %.1f x as much as they differ "
                               "from each other",
                               near, score)});
  };
  for (int64_t k = 1; k + 1 < n; ++k) {
    const double near = std::min(adjacent[k - 1], adjacent[k]);
    const double score = near / std::max(skip[k - 1], 1.0);
    if (score > p.defectScore && near > p.defectMinHu) report(k, score, near);
  }
  // End slices have one neighbour: compare with the step between the next two slices.
  if (n >= 3) {
    const double s0 = adjacent[0] / std::max(adjacent[1], 1.0);
    if (s0 > p.defectScore && adjacent[0] > p.defectMinHu) report(0, s0, adjacent[0]);
    const double s1 = adjacent[n - 2] / std::max(adjacent[n - 3], 1.0);
    if (s1 > p.defectScore && adjacent[n - 2] > p.defectMinHu) report(n - 1, s1, adjacent[n - 2]);
  }
}

std::vector<int64_t> defectiveSlices(const ScanInfo& info) {
  std::vector<int64_t> out;
  for (const auto& i : info.issues)
    if (i.kind == SliceIssueKind::Defective) out.push_back(i.slice);
  return out;
}

Status replaceSlices(image::ScanVolume& vol, const std::vector<int64_t>& slices) {
  const int64_t n = vol.geom.dims[2], plane = vol.geom.dims[0] * vol.geom.dims[1];
  const std::set<int64_t> bad(slices.begin(), slices.end());
  for (int64_t k : bad)
    if (k < 0 || k >= n) return badInput("slice " + std::to_string(k) + " is outside 0.." + std::to_string(n - 1));
  if (int64_t(bad.size()) >= n) return badInput("cannot replace every slice");
  for (int64_t k : bad) {
    int64_t a = k - 1, b = k + 1;
    while (a >= 0 && bad.count(a)) --a;
    while (b < n && bad.count(b)) ++b;
    int16_t* dst = vol.data.data() + k * plane;
    const int16_t* pa = a >= 0 ? vol.data.data() + a * plane : nullptr;
    const int16_t* pb = b < n ? vol.data.data() + b * plane : nullptr;
    const double t = (pa && pb) ? double(k - a) / double(b - a) : 0.0;
    for (int64_t i = 0; i < plane; ++i) {
      if (pa && pb) dst[i] = int16_t(std::lround((1 - t) * pa[i] + t * pb[i]));
      else dst[i] = pa ? pa[i] : pb[i];
    }
  }
  return ok();
}

Status refuseGaps(const ScanInfo& info) {
  for (const auto& issue : info.issues)
    if (issue.kind == SliceIssueKind::Gap)
      return badInput("the series has a gap at " + issue.file + " (" + issue.detail + "); it cannot be placed on a regular grid");
  return ok();
}

}  // namespace osteo::io
