#pragma once
// Runs a VTK algorithm under a TaskContext: progress is forwarded and cancel aborts the filter.
#include "base/Result.h"
#include "base/TaskContext.h"

class vtkAlgorithm;

namespace osteo::surface {

// Updates `filter`; returns Cancelled if ctx was cancelled meanwhile.
Status runVtk(vtkAlgorithm* filter, const TaskContext& ctx, const char* what);

}  // namespace osteo::surface
