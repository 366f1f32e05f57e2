#include "segmentation/HoleFill.h"

#include <atomic>
#include <vector>

#include "base/Parallel.h"
#include "segmentation/LabelTable.h"

namespace osteo::segmentation {

int64_t fillHolesAxial(image::LabelVolume& labels, uint8_t label) {
  const int64_t nx = labels.geom.dims[0], ny = labels.geom.dims[1], nz = labels.geom.dims[2];
  std::atomic<int64_t> filled{0};
  parallelFor(0, nz, [&](int64_t k) {
    uint8_t* s = labels.data.data() + k * nx * ny;
    // 0 = unvisited non-label, 1 = label, 2 = reached from the border
    std::vector<uint8_t> state(nx * ny);
    std::vector<int64_t> stack;
    for (int64_t i = 0; i < nx * ny; ++i) state[i] = s[i] == label ? 1 : 0;
    auto seed = [&](int64_t i) {
      if (state[i] == 0) {
        state[i] = 2;
        stack.push_back(i);
      }
    };
    for (int64_t x = 0; x < nx; ++x) seed(x), seed(x + (ny - 1) * nx);
    for (int64_t y = 0; y < ny; ++y) seed(y * nx), seed(nx - 1 + y * nx);
    while (!stack.empty()) {
      const int64_t p = stack.back();
      stack.pop_back();
      const int64_t x = p % nx, y = p / nx;
      if (x > 0) seed(p - 1);
      if (x + 1 < nx) seed(p + 1);
      if (y > 0) seed(p - nx);
      if (y + 1 < ny) seed(p + nx);
    }
    int64_t n = 0;
    for (int64_t i = 0; i < nx * ny; ++i)
      if (state[i] == 0) {
        s[i] = label;
        ++n;
      }
    filled += n;
  });
  return filled;
}

Result<int64_t> fillHoles(image::LabelVolume& labels, const HoleFillParams& p) {
  auto chosen = labelsChosen(labels, p.labels, p.kStage);
  if (!chosen) return chosen.error();
  int64_t filled = 0;
  for (uint8_t l : *chosen) filled += fillHolesAxial(labels, l);
  return filled;
}

}  // namespace osteo::segmentation
