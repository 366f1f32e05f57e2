#pragma once
// Exact triangle-triangle intersection with Shewchuk's orient3d (TetGen's predicates), so our
// self-intersection test agrees with `tetgen -d`: triangles without a common node must not touch
// at all; triangles sharing one node may meet only there; triangles sharing an edge may not fold
// onto each other (coplanar on the same side of the edge).
#include "surface/Surface.h"

namespace osteo::surface {

// Sets the predicates' global state (shared with TetGen, which resets it for its own input): call
// before a batch of trianglesIntersect calls in the same thread.
void initExactPredicates();
bool trianglesIntersect(const Surface& s, const Triangle& x, const Triangle& y);

}  // namespace osteo::surface
