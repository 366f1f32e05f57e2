#pragma once
// What the 3D view shows of the meshes (reference chapters 7-9, "visual mesh-quality inspection"):
// one surface per label in its colour, opacity and visibility (a failed one ghosted, its offending
// triangles in red); the tetrahedral mesh as the boundary
// of the elements kept by the clipping planes (whole elements, so cut faces show the inside), coloured
// by region or by a quality measure; a selection of elements (from the quality histogram) drawn
// solid while the rest is ghosted; the clipping planes as translucent squares; and element picking.
#include <array>
#include <memory>
#include <optional>
#include <vector>

#include <vtkSmartPointer.h>

#include "surface/Surface.h"
#include "volmesh/Quality.h"
#include "volmesh/TetMesh.h"

class vtkActor;
class vtkRenderer;
class vtkPoints;
class vtkPolyData;

namespace osteo::widgets {

struct LabelSurface {
  uint8_t label = 1;
  std::shared_ptr<const surface::Surface> surface;
  std::array<uint8_t, 3> rgb{255, 255, 255};
  double opacity = 1.0;
  bool visible = true;
  std::vector<int32_t> offending;  // triangles drawn in a strong colour over the rest ghosted (a failed surface)
};

class MeshScene {
 public:
  explicit MeshScene(vtkRenderer* renderer);
  ~MeshScene();

  void setSurfaces(const std::vector<LabelSurface>& surfaces);
  // The mesh, its element qualities, and the colour of each region (label value -> rgb).
  void setMesh(std::shared_ptr<const volmesh::TetMesh> mesh, std::shared_ptr<const std::vector<volmesh::ElementQuality>> q,
               const std::array<std::array<uint8_t, 3>, 256>& regionColours);
  void setColouring(std::optional<volmesh::QualityMeasure> measure);  // nullopt: region colours
  void setClipPlanes(const std::vector<volmesh::Plane>& planes);
  void setSelection(std::optional<std::vector<int32_t>> elements);  // shown solid; the rest ghosted
  void setMeshVisible(bool visible);

  // The element under display pixel (x, y) (VTK's origin, bottom left), or -1.
  int32_t pick(int x, int y) const;
  int64_t shownElements() const { return shown_; }   // drawn solid
  int64_t shownTriangles() const { return triangles_; }
  const std::vector<volmesh::Plane>& clipPlanes() const { return planes_; }
  bool hasMesh() const { return mesh_ != nullptr; }
  int visibleSurfaces() const;  // label surfaces drawn (visible and not fully transparent)
  int64_t highlightedTriangles() const { return highlighted_; }  // offending triangles drawn
  std::array<double, 6> meshBounds() const;  // xmin, xmax, ymin, ymax, zmin, zmax

 private:
  void rebuild();
  static bool samePlanes(const std::vector<volmesh::Plane>& x, const std::vector<volmesh::Plane>& y);
  vtkSmartPointer<vtkPolyData> facesOf(const std::vector<int32_t>& elements, bool colour) const;

  vtkRenderer* renderer_;
  std::vector<vtkSmartPointer<vtkActor>> surfaceActors_, highlightActors_;
  int64_t highlighted_ = 0;
  std::shared_ptr<const volmesh::TetMesh> mesh_;
  std::shared_ptr<const std::vector<volmesh::ElementQuality>> quality_;
  std::array<std::array<uint8_t, 3>, 256> regionColours_{};
  vtkSmartPointer<vtkPoints> points_;
  vtkSmartPointer<vtkActor> solid_, ghost_;
  std::vector<vtkSmartPointer<vtkActor>> planeActors_;
  std::optional<volmesh::QualityMeasure> colouring_;
  std::vector<volmesh::Plane> planes_;
  std::optional<std::vector<int32_t>> selection_;
  std::vector<int32_t> kept_;                 // elements the planes keep (cached with the planes)
  std::vector<volmesh::Plane> keptPlanes_;
  bool keptValid_ = false;
  vtkSmartPointer<vtkPolyData> ghostData_;  // the faces of kept_, drawn ghosted under a selection
  bool meshVisible_ = true;
  int64_t shown_ = 0, triangles_ = 0;
};

// Quality colour: red (poor) to green (good) over the measure's usual range.
std::array<uint8_t, 3> qualityColour(volmesh::QualityMeasure m, double value);

}  // namespace osteo::widgets
