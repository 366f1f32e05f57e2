#pragma once
// A workstation session as a recipe that `osteomesh-cli run` executes, on the same scan or on
// another of the same patient position: what the session's label map came from, not its hand edits.
// Walking the project's edits in order: defective slices replaced, the filter chains applied, the
// last snake result (its ROI, intensity region and snake parameters, with the iterations it
// actually ran) and the clean-up steps after it (fill holes, keep largest). Positions are written in
// world millimetres (the crop as roi_mm, the bubbles as bubbles_mm), so they land on the same
// anatomy in another scan's grid. Hand edits (brush, polygon, erase) do not transfer: they are
// counted, for the user to be told.
#include "base/Geometry.h"
#include "base/Result.h"
#include "document/Project.h"
#include "pipeline/Recipe.h"

namespace osteo::document {

struct SessionRecipe {
  pipeline::Recipe recipe;
  int handEdits = 0;  // label edits left out (after the last snake result or before it)
};

// `scanGrid`: the project's scan's grid as read, before any crop.
Result<SessionRecipe> recipeFromProject(const ProjectState& project, const Geometry& scanGrid);

}  // namespace osteo::document
