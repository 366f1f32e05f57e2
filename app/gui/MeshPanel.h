#pragma once
// The mesh panel (reference chapters 7-9): the labels to mesh and the surface recipe (SMOOTH, SDS,
// SQCS with the reference defaults, or any parameters: the form), its per-stage table of elements,
// nodes and memory, which surface the 3D view shows, the validation and repair report; then TetGen's
// characteristic length and quality bound, the mesh's counts and quality, the quality histogram
// whose bin range selects elements, colouring by quality, clipping planes with their A, B, C, D,
// the picked element, standard camera views and export.
#include <QWidget>
#include <vector>

#include "pipeline/MeshStages.h"
#include "segmentation/LabelTable.h"
#include "surface/SurfaceRecipe.h"
#include "volmesh/Quality.h"
#include "volmesh/TetGenMesher.h"

class QComboBox;
class QLabel;
class QListWidget;
class QPlainTextEdit;
class QPushButton;
class QTableWidget;
class QDoubleSpinBox;
class QCheckBox;

namespace osteo::widgets {
class QualityHistogramView;
}

namespace osteo::app {

class ParamForm;

enum class SurfaceShown { Iso, Smoothed, Final, SideBySide };

class MeshPanel : public QWidget {
  Q_OBJECT
 public:
  explicit MeshPanel(QWidget* parent = nullptr);

  void setLabels(const segmentation::LabelTable& table, uint8_t active);
  std::vector<uint8_t> checkedLabels() const;
  surface::SurfaceParams surfaceParams() const;
  void setSurfaceParams(const surface::SurfaceParams& p);
  volmesh::TetParams tetParams() const;
  void setTetParams(const volmesh::TetParams& p);
  SurfaceShown surfaceShown() const;
  std::optional<volmesh::QualityMeasure> colouring() const;  // nullopt: by region
  volmesh::QualityMeasure histogramMeasure() const;          // the colouring's, rho when by region

  // Results to show.
  void showSurfaceStages(const surface::LabelSurfaces& results,
                         const segmentation::LabelTable& table);
  void showTetSummary(const volmesh::QualitySummary& s, const volmesh::ImproveReport& improvement, bool retried);
  void showQualityWarning(int64_t offending, double boundDeg);  // hidden when none
  void clearTets();  // no volume mesh: its summary, warning and picked element gone
  void showPicked(const QString& text);
  widgets::QualityHistogramView* histogram() const { return histogram_; }

  // Clipping planes: the list and the A, B, C, D fields of the selected one.
  const std::vector<volmesh::Plane>& planes() const { return planes_; }
  int activePlane() const;
  void setPlanes(const std::vector<volmesh::Plane>& planes);  // from a drag in the 3D view; no signal
  void setDefaultPlane(const volmesh::Plane& p) { defaultPlane_ = p; }  // what Add plane adds

  QPushButton* button(const QString& name) const;  // by object name, for tests
  QTableWidget* stageTable() const { return stages_; }
  QPlainTextEdit* report() const { return report_; }
  QComboBox* colourBox() const { return colourBy_; }
  QComboBox* shownBox() const { return shown_; }
  void setBusy(bool busy);
  // The labels changed since the shown meshes were made: said above them until they are made again.
  void setStale(bool stale);
  bool showsStale() const;
  QWidget* staleNotice() const;

 signals:
  void becameStale();
  void runSurface();
  void runTets();
  void exportRequested();
  void surfaceShownChanged();
  void colouringChanged();
  void planesChanged();
  void viewFrom(int direction);  // 0 anterior, 1 lateral, 2 superior
  void slicesToggled(bool shown);

 private:
  void refreshPlanes(int select);
  void showPlane(int row);
  QListWidget* labels_ = nullptr;
  QComboBox* recipe_ = nullptr;
  ParamForm* surfaceForm_ = nullptr;
  ParamForm* tetForm_ = nullptr;
  QTableWidget* stages_ = nullptr;
  QComboBox* shown_ = nullptr;
  QPlainTextEdit* report_ = nullptr;
  QLabel* summary_ = nullptr;
  QLabel* qualityWarning_ = nullptr;
  QLabel* stale_ = nullptr;
  QComboBox* colourBy_ = nullptr;
  widgets::QualityHistogramView* histogram_ = nullptr;
  QListWidget* planeList_ = nullptr;
  QDoubleSpinBox* abcd_[4] = {};
  QLabel* picked_ = nullptr;
  std::vector<volmesh::Plane> planes_;
  volmesh::Plane defaultPlane_{0, 0, 1, 0};
  std::vector<QPushButton*> jobButtons_;
  bool userTicked_ = false;
};

}  // namespace osteo::app
