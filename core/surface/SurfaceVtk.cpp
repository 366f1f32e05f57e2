#include "surface/SurfaceVtk.h"

#include <vtkCellArray.h>
#include <vtkIdList.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

namespace osteo::surface {

vtkSmartPointer<vtkPolyData> toPolyData(const Surface& s) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(vtkIdType(s.points.size()));
  for (size_t i = 0; i < s.points.size(); ++i) points->SetPoint(vtkIdType(i), s.points[i].data());
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  polys->AllocateExact(vtkIdType(s.triangles.size()), vtkIdType(3 * s.triangles.size()));
  for (const auto& t : s.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    polys->InsertNextCell(3, ids);
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(points);
  pd->SetPolys(polys);
  return pd;
}

Surface fromPolyData(vtkPolyData* pd) {
  Surface s;
  if (!pd || !pd->GetPoints()) return s;
  s.points.resize(size_t(pd->GetNumberOfPoints()));
  for (vtkIdType i = 0; i < pd->GetNumberOfPoints(); ++i) pd->GetPoint(i, s.points[size_t(i)].data());
  vtkCellArray* polys = pd->GetPolys();
  s.triangles.reserve(size_t(polys->GetNumberOfCells()));
  auto ids = vtkSmartPointer<vtkIdList>::New();
  for (polys->InitTraversal(); polys->GetNextCell(ids);)
    if (ids->GetNumberOfIds() == 3)
      s.triangles.push_back({int32_t(ids->GetId(0)), int32_t(ids->GetId(1)), int32_t(ids->GetId(2))});
  return s;
}

}  // namespace osteo::surface
