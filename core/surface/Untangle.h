#pragma once
// Local undo of self-intersections: the nodes of crossing triangles (and their one-ring) move back
// towards their positions in a reference surface of the same connectivity that does not cross
// there (the iso-surface before smoothing). Only the offending region moves; each round halves
// the remaining displacement, and after `rounds` the region is the reference's.
#include <cstdint>

#include "surface/Surface.h"

namespace osteo::surface {

struct UntangleReport {
  int64_t movedNodes = 0;
  int rounds = 0;
  int64_t remainingPairs = 0;  // crossings the reference has as well (nothing to go back to)
};

UntangleReport untangle(Surface& s, const Surface& reference, int rounds = 12);

}  // namespace osteo::surface
