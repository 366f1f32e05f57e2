#pragma once
// Conversions between Surface and vtkPolyData for the VTK filters (core-internal).
#include <vtkSmartPointer.h>

#include "surface/Surface.h"

class vtkPolyData;

namespace osteo::surface {

vtkSmartPointer<vtkPolyData> toPolyData(const Surface& s);
Surface fromPolyData(vtkPolyData* pd);  // polygons only; non-triangles are skipped

}  // namespace osteo::surface
