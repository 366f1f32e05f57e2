#pragma once
// Walls that smoothing or clustering squeezed thinner than a fraction of a voxel, and parts of the
// surface that nearly touch across a gap, leave TetGen no room: its tetrahedra there join nodes a
// tenth of a millimetre apart on the two sheets and are slivers whatever it does, since switch Y
// keeps the surface. Each node closer than `minGap` to the other sheet (a ray along its normal,
// inwards for the wall's thickness, outwards for the gap) moves away from it by half the shortfall,
// at most `maxMove` in all; a move that would make triangles cross is undone locally.
#include <cstdint>

#include "surface/Surface.h"

namespace osteo::surface {

// Returns the number of nodes moved.
int64_t separateSheets(Surface& s, double minGap, double maxMove);

}  // namespace osteo::surface
