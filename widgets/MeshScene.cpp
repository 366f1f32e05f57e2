#include "MeshScene.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkIntArray.h>
#include <vtkPlaneSource.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

#include "surface/SurfaceVtk.h"

namespace osteo::widgets {
namespace {
constexpr double kGhost[3] = {0.8, 0.8, 0.85};  // what is shown behind a selection or a failure
}  // namespace

std::array<uint8_t, 3> qualityColour(volmesh::QualityMeasure m, double v) {
  // t = 0 poor ... 1 good, over the range a mesh user reads: rho [0, 1], dihedral [0, 70.5] degrees,
  // radius-edge [0.612 (regular), 3].
  double t = 0;
  switch (m) {
    case volmesh::QualityMeasure::Rho: t = v; break;
    case volmesh::QualityMeasure::MinDihedral: t = v / 70.53; break;
    case volmesh::QualityMeasure::RadiusEdge: t = 1 - (v - 0.612) / (3 - 0.612); break;
    case volmesh::QualityMeasure::Volume: t = 0.5; break;
  }
  t = std::clamp(t, 0.0, 1.0);
  return {uint8_t(255 * std::min(1.0, 2 * (1 - t))), uint8_t(255 * std::min(1.0, 2 * t)), 40};
}

MeshScene::MeshScene(vtkRenderer* renderer) : renderer_(renderer) {
  for (auto* a : {&solid_, &ghost_}) {
    *a = vtkSmartPointer<vtkActor>::New();
    (*a)->SetMapper(vtkSmartPointer<vtkPolyDataMapper>::New());
    (*a)->SetVisibility(false);
    renderer_->AddActor(*a);
  }
  ghost_->GetProperty()->SetOpacity(0.12);
  ghost_->GetProperty()->SetColor(kGhost[0], kGhost[1], kGhost[2]);
  ghost_->PickableOff();
  solid_->GetProperty()->EdgeVisibilityOn();  // element edges, as mesh viewers show them
  solid_->GetProperty()->SetEdgeColor(0.25, 0.25, 0.25);
  solid_->GetProperty()->SetAmbient(0.25);  // the cut faces stay readable whatever the light
}

MeshScene::~MeshScene() {
  for (auto* actors : {&surfaceActors_, &highlightActors_, &planeActors_})
    for (auto& a : *actors) renderer_->RemoveActor(a);
  renderer_->RemoveActor(solid_);
  renderer_->RemoveActor(ghost_);
}

void MeshScene::setSurfaces(const std::vector<LabelSurface>& surfaces) {
  for (auto* actors : {&surfaceActors_, &highlightActors_}) {
    for (auto& a : *actors) renderer_->RemoveActor(a);
    actors->clear();
  }
  highlighted_ = 0;
  auto addActor = [this](const surface::Surface& s, std::vector<vtkSmartPointer<vtkActor>>& actors) {
    auto actor = vtkSmartPointer<vtkActor>::New();
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(surface::toPolyData(s));
    actor->SetMapper(mapper);
    actor->PickableOff();
    renderer_->AddActor(actor);
    actors.push_back(actor);
    return actor->GetProperty();
  };
  for (const auto& s : surfaces) {
    if (!s.surface) continue;
    auto* look = addActor(*s.surface, surfaceActors_);
    surfaceActors_.back()->SetVisibility(s.visible);
    if (s.offending.empty()) {
      look->SetColor(s.rgb[0] / 255.0, s.rgb[1] / 255.0, s.rgb[2] / 255.0);
      look->SetOpacity(s.opacity);
      continue;
    }
    // A failed surface as the quality selection's ghost: grey and faint, so that the only colour in
    // the view is the offending triangles', whatever the label's colour.
    look->SetColor(kGhost[0], kGhost[1], kGhost[2]);
    look->SetOpacity(0.25);
    if (!s.visible) continue;
    surface::Surface bad;
    bad.points = s.surface->points;
    for (int32_t t : s.offending)
      if (t >= 0 && size_t(t) < s.surface->triangles.size()) bad.triangles.push_back(s.surface->triangles[size_t(t)]);
    highlighted_ += int64_t(bad.triangles.size());
    // Edges drawn wide so that triangles smaller than a pixel still show.
    look = addActor(bad, highlightActors_);
    look->SetColor(1.0, 0.1, 0.1);
    look->SetAmbient(0.6);
    look->EdgeVisibilityOn();
    look->SetEdgeColor(1.0, 0.1, 0.1);
    look->SetLineWidth(3);
  }
}

void MeshScene::setMesh(std::shared_ptr<const volmesh::TetMesh> mesh,
                        std::shared_ptr<const std::vector<volmesh::ElementQuality>> q,
                        const std::array<std::array<uint8_t, 3>, 256>& regionColours) {
  mesh_ = std::move(mesh);
  quality_ = std::move(q);
  regionColours_ = regionColours;
  selection_.reset();
  keptValid_ = false;
  points_ = vtkSmartPointer<vtkPoints>::New();
  if (mesh_) {
    points_->SetNumberOfPoints(vtkIdType(mesh_->points.size()));
    for (size_t i = 0; i < mesh_->points.size(); ++i) points_->SetPoint(vtkIdType(i), mesh_->points[i].data());
  }
  rebuild();
}

// The setters rebuild only on a real change: a new mesh is followed by its colouring, planes and
// selection being set again, and each rebuild walks every kept element's faces.
void MeshScene::setColouring(std::optional<volmesh::QualityMeasure> m) {
  if (m == colouring_) return;
  colouring_ = m;
  rebuild();
}

void MeshScene::setClipPlanes(const std::vector<volmesh::Plane>& planes) {
  if (samePlanes(planes, planes_)) return;
  planes_ = planes;
  rebuild();
}

void MeshScene::setSelection(std::optional<std::vector<int32_t>> elements) {
  if (!elements && !selection_) return;
  selection_ = std::move(elements);
  rebuild();
}

bool MeshScene::samePlanes(const std::vector<volmesh::Plane>& x, const std::vector<volmesh::Plane>& y) {
  return x.size() == y.size() && std::equal(x.begin(), x.end(), y.begin(), [](const auto& a, const auto& b) {
           return a.a == b.a && a.b == b.b && a.c == b.c && a.d == b.d;
         });
}

void MeshScene::setMeshVisible(bool visible) {
  meshVisible_ = visible;
  rebuild();
}

int MeshScene::visibleSurfaces() const {
  return int(std::count_if(surfaceActors_.begin(), surfaceActors_.end(), [](const vtkSmartPointer<vtkActor>& a) {
    return a->GetVisibility() && a->GetProperty()->GetOpacity() > 0;
  }));
}

std::array<double, 6> MeshScene::meshBounds() const {
  std::array<double, 6> b{0, 0, 0, 0, 0, 0};
  if (!mesh_ || mesh_->points.empty()) return b;
  b = {1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  for (const Vec3& p : mesh_->points)
    for (int a = 0; a < 3; ++a) {
      b[2 * a] = std::min(b[2 * a], p[a]);
      b[2 * a + 1] = std::max(b[2 * a + 1], p[a]);
    }
  return b;
}

vtkSmartPointer<vtkPolyData> MeshScene::facesOf(const std::vector<int32_t>& elements, bool colour) const {
  const auto faces = volmesh::boundaryFaces(*mesh_, &elements);
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  cells->AllocateExact(vtkIdType(faces.size()), vtkIdType(3 * faces.size()));
  auto owner = vtkSmartPointer<vtkIntArray>::New();
  owner->SetName("element");
  owner->SetNumberOfValues(vtkIdType(faces.size()));
  auto rgb = vtkSmartPointer<vtkUnsignedCharArray>::New();
  rgb->SetName("colour");
  rgb->SetNumberOfComponents(3);
  if (colour) rgb->SetNumberOfTuples(vtkIdType(faces.size()));
  for (size_t i = 0; i < faces.size(); ++i) {
    const auto& t = mesh_->tets[size_t(faces[i].tet)];
    vtkIdType ids[3];
    int n = 0;
    for (int v = 0; v < 4; ++v)
      if (v != faces[i].face) ids[n++] = t[size_t(v)];
    cells->InsertNextCell(3, ids);
    owner->SetValue(vtkIdType(i), faces[i].tet);
    if (colour) {
      const auto c = colouring_ ? qualityColour(*colouring_, volmesh::measureOf((*quality_)[size_t(faces[i].tet)], *colouring_))
                                : regionColours_[size_t(std::clamp(mesh_->region.empty() ? 1 : mesh_->region[size_t(faces[i].tet)], 0, 255))];
      rgb->SetTypedTuple(vtkIdType(i), c.data());
    }
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(points_);
  pd->SetPolys(cells);
  pd->GetCellData()->AddArray(owner);
  if (colour) pd->GetCellData()->SetScalars(rgb);
  return pd;
}

void MeshScene::rebuild() {
  for (auto& a : planeActors_) renderer_->RemoveActor(a);
  planeActors_.clear();
  solid_->SetVisibility(false);
  ghost_->SetVisibility(false);
  shown_ = triangles_ = 0;
  if (!mesh_ || !meshVisible_) return;
  // The clipped part and its ghost depend on the planes only: kept while the selection changes.
  if (!keptValid_ || !samePlanes(planes_, keptPlanes_)) {
    kept_ = volmesh::clipElements(*mesh_, planes_);
    keptPlanes_ = planes_;
    keptValid_ = true;
    ghostData_ = nullptr;
  }
  std::vector<int32_t> solid = kept_;
  if (selection_) {
    std::vector<int32_t> sel = *selection_;
    std::sort(sel.begin(), sel.end());
    solid.clear();
    std::set_intersection(kept_.begin(), kept_.end(), sel.begin(), sel.end(), std::back_inserter(solid));
    if (!ghostData_) ghostData_ = facesOf(kept_, false);
    vtkPolyDataMapper::SafeDownCast(ghost_->GetMapper())->SetInputData(ghostData_);
    ghost_->SetVisibility(true);
  }
  // A selection is drawn in one strong colour over the ghost (its elements' own colours, often the
  // ghost's greys, made them specks), the whole mesh in its colouring.
  auto pd = facesOf(solid, !selection_);
  auto* mapper = vtkPolyDataMapper::SafeDownCast(solid_->GetMapper());
  mapper->SetInputData(pd);
  mapper->SetScalarModeToUseCellData();
  mapper->SetColorModeToDirectScalars();
  mapper->SetScalarVisibility(!selection_);
  solid_->GetProperty()->SetColor(1.0, 0.15, 0.75);
  solid_->SetVisibility(true);
  shown_ = int64_t(solid.size());
  triangles_ = pd->GetNumberOfPolys();
  // Each plane as a translucent square over the mesh's extent, centred on the mesh's centre projection.
  const auto b = meshBounds();
  const double size = std::max({b[1] - b[0], b[3] - b[2], b[5] - b[4]}) * 0.75;
  const Vec3 c{(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  for (const auto& p : planes_) {
    const double len = std::sqrt(p.a * p.a + p.b * p.b + p.c * p.c);
    if (len == 0) continue;
    const Vec3 n{p.a / len, p.b / len, p.c / len};
    const double dist = (n[0] * c[0] + n[1] * c[1] + n[2] * c[2]) + p.d / len;
    const Vec3 o{c[0] - dist * n[0], c[1] - dist * n[1], c[2] - dist * n[2]};
    auto source = vtkSmartPointer<vtkPlaneSource>::New();
    source->SetOrigin(-size, -size, 0);
    source->SetPoint1(size, -size, 0);
    source->SetPoint2(-size, size, 0);
    source->SetCenter(o[0], o[1], o[2]);
    source->SetNormal(n[0], n[1], n[2]);
    source->Update();
    auto actor = vtkSmartPointer<vtkActor>::New();
    auto m = vtkSmartPointer<vtkPolyDataMapper>::New();
    m->SetInputData(source->GetOutput());
    actor->SetMapper(m);
    actor->GetProperty()->SetColor(0.3, 0.7, 1.0);
    actor->GetProperty()->SetOpacity(0.2);
    actor->PickableOff();
    renderer_->AddActor(actor);
    planeActors_.push_back(actor);
  }
}

int32_t MeshScene::pick(int x, int y) const {
  if (!mesh_ || !solid_->GetVisibility()) return -1;
  auto picker = vtkSmartPointer<vtkCellPicker>::New();
  picker->SetTolerance(0.0005);
  picker->PickFromListOn();
  picker->AddPickList(solid_);
  if (!picker->Pick(x, y, 0, renderer_)) return -1;
  auto* pd = vtkPolyData::SafeDownCast(picker->GetDataSet());
  if (!pd || picker->GetCellId() < 0) return -1;
  auto* owner = vtkIntArray::SafeDownCast(pd->GetCellData()->GetArray("element"));
  return owner ? owner->GetValue(picker->GetCellId()) : -1;
}

}  // namespace osteo::widgets
