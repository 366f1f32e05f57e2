#pragma once
// The workstation window: tri-planar slice views with a linked crosshair plus the 3D view, in
// 2x2, one-large-plus-three or single-view layouts; scan opening off the GUI thread with a progress
// bar and cancel; the metadata panel with the slice-check findings; window/level presets; and the
// interactive segmentation: filter chain with live preview, stretch curve, intensity region, bubbles
// and the step-by-step snake, brush and polygon correction of the labels (MainWindowSegmentation.cpp).
#include <QFutureWatcher>
#include <QElapsedTimer>
#include <QMainWindow>
#include <functional>
#include <memory>
#include <optional>

#include "base/TaskContext.h"
#include "document/Document.h"
#include "document/Project.h"
#include "image/Crop.h"
#include "io/Scan.h"
#include "JobRunner.h"
#include "SliceView.h"
#include "tools/LabelTool.h"
#include "image/ContrastStretch.h"
#include "pipeline/FilterChain.h"
#include "pipeline/MeshStages.h"
#include "pipeline/Recipe.h"
#include "document/DerivedMeshes.h"
#include "document/Replay.h"
#include "document/SessionRecipe.h"
#include "document/Settings.h"
#include "segmentation/Bubble.h"
#include "segmentation/IntensityRegion.h"
#include "segmentation/LabelEdit.h"
#include "segmentation/LabelTable.h"
#include "segmentation/SpeedField.h"

class QLabel;
class QProgressBar;
class QPushButton;
class QTableWidget;
class QGridLayout;
class QComboBox;
class QDoubleSpinBox;
class QCheckBox;
class QUndoStack;
class QTimer;
class QStackedWidget;

namespace osteo::widgets {
class SliceView;
class VolumeView3D;
class HistogramView;
}  // namespace osteo::widgets

namespace osteo::app {

class FilterPanel;
class SnakePanel;
class LabelPanel;
class ToolPanel;
class SnakeRunner;
struct ParkedSnake;
class MeshPanel;
class WelcomePage;
class PolygonTool;
class GuidePanel;
class ClassifierPanel;
struct SnakeFrame;

enum class Layout { Grid2x2, OneLargeThreeSmall, Single };

// Every edit is journalled (document::Journal, in the session folder: $OSTEO_SESSION or the
// application data folder) before it is applied; a session that did not end cleanly is offered for
// recovery at the next start. Projects (NAME.osteo folders) save the same state.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  void setScan(io::Scan scan);          // shows an already loaded scan (journalled as opened)
  void openPhantom();                   // the bundled phantom ("phantom" as the document's scan)
  void openDicomFolderDialog();
  void openScanFileDialog();
  void openProjectDialog();
  WelcomePage* welcomePage() const { return welcome_; }
  bool showsWelcome() const;
  void openScan(const QString& path, const std::string& seriesUid = {});  // loads in the background
  void setLayoutMode(Layout l, int single = 0);
  void setWindowLevel(double window, double level);
  // The bone probability overlay, when shown: the thresholds' (over the slices, and their sigmoid over
  // the histogram) or the classifier's map (made by a job if the shown one is not of this ROI and scan).
  void showSpeedOverlay();
  segmentation::IntensityRegionParams regionParams() const;  // the panel's thresholds and smoothness
  // Sets the panel (without echoing its change signals) and shows the overlay if `shown`.
  void setRegionPanel(const segmentation::IntensityRegionParams& p, bool shown);
  // Loads a bone's preset (reference Tables 9.5-9.7): filter chain, thresholds, contrast window, snake forces, label.
  Status applyPreset(const QString& bone);
  widgets::SliceView* sliceView(int i) const { return views_[i]; }  // 0 axial, 1 sagittal, 2 coronal
  widgets::VolumeView3D* view3D() const { return view3d_; }
  bool loading() const { return loadingScan_; }
  QString statusText() const;
  const image::ScanVolume* volume() const { return doc_.volume().get(); }
  const std::optional<image::Box>& roi() const { return viewState_->roi(); }
  void setRoi(const std::optional<image::Box>& roi);
  void cropToRoi();  // an undoable edit
  void replaceDefectiveSlices();  // interpolates the slices the check reported (before any crop)
  QUndoStack* undoStack() const { return undo_; }
  widgets::HistogramView* histogramView() const { return histogram_; }
  // The document (scan, label map, undo history, journal): every change goes through it.
  const document::Document& document() const { return doc_; }
  // The undo stack's commands undo and redo the document's edits through here.
  void undoEdit();
  void redoEdit();
  bool mirroringHistory() const { return mirroring_; }

  // Segmentation.
  image::LabelVolume* labels() const { return doc_.labels().get(); }
  void labelsEdited();  // the label map changed in place: redraw
  const std::vector<segmentation::Bubble>& bubbles() const { return bubbles_; }
  int selectedBubble() const { return selectedBubble_; }
  GuidePanel* guidePanel() const { return guide_; }
  // Undoable; `labelsAdded`: lines the change added to the label table (suggestions), which its
  // undo takes out again.
  void setBubbles(std::vector<segmentation::Bubble> bubbles, int selected, std::vector<segmentation::Label> labelsAdded = {});
  // The bubbles of an undo or redo, with the snake they had when it is still parked.
  void restoreBubbles(std::vector<segmentation::Bubble> bubbles, int selected, const ParkedSnake* snake);
  // The label table with `lines` put in (those it lacks) or taken out (by value), journalled.
  void setLabelLines(const std::vector<segmentation::Label>& lines, bool present);
  void newBubbleGesture() { ++bubbleGesture_; }  // a press: the next bubble changes are a command of their own
  void setStretch(const image::StretchParams& s);
  const image::StretchParams& stretch() const { return stretch_; }
  // The stretch curve of reference Fig. 5.1: [lo, hi] stretched over the scan's whole range, which
  // the window then shows.
  void stretchWindow(double lo, double hi);
  // A label-map change made by a tool, journalled, applied and pushed as undoable; `painted`: the
  // tool already painted it as a preview (document::Document::performPainted). `from`: the recipe
  // stages that made it ({"label", "roi", "stages"}), for Save recipe and provenance; null for a hand edit.
  void commitLabelEdit(segmentation::LabelDelta delta, bool painted, const QString& what, const nlohmann::json& from = nullptr);
  void applyFilterChain(bool roiOnly);  // a job; undoable once done
  void finishSnake();                   // the newest contour into the active label
  // Jobs on every label or, as the tool panel says, the active one (one undoable edit each).
  void fillHolesOfLabels();
  void keepLargestOfLabels();
  void solidifyLabels();
  void suggestBubbles();       // a job: one bubble per unseeded bone of the ROI, added to the bubbles
  // The active label's voxels above the crosshair's axial plane become a new label: one undoable edit.
  void splitActiveLabelAbove();
  void mergeActiveLabelInto(uint8_t into);
  // A job: where labels touch, the boundary moves to the neck between them (one undoable edit).
  void splitJoints();
  // A job: every label's partial-volume halo trimmed against the scan (one undoable edit).
  void trimEdges();
  // A job: the last preset's clean-up stages, in order, on the label map (one undoable edit).
  void cleanUpAsThePreset();
  // A job editing a copy of the whole map (`edit` says why it could not; its count is not used),
  // then one undoable edit named `what`, made by the recipe stages `stages`, of the voxels that
  // still hold what it saw; `done` words the status message from the voxels changed.
  void editAllLabels(const QString& running, const QString& what, const nlohmann::json& stages,
                     std::function<Result<int64_t>(image::LabelVolume&, TaskContext&)> edit,
                     std::function<QString(int64_t)> done);
  // Voxels (offsets, all holding label `from`) moved into a new label, the active one from then on, in
  // one undoable edit named `what`; the new label's value, or 0 (said) when all 255 are used.
  uint8_t moveToNewLabel(const std::vector<int64_t>& voxels, uint8_t from, const QString& what);
  QString labelName(uint8_t value) const;  // the label table's name, else "label N"
  // The classifier (MainWindowClassifier.cpp): the brush in the bone or the not-bone strokes' label
  // (the latter made on first use), training on the strokes inside the ROI (a job), and the not-bone
  // strokes erased (one undoable edit).
  void paintStrokes(bool bone);
  void trainClassifier();
  void clearNotBoneStrokes();
  ClassifierPanel* classifierPanel() const { return classifierPanel_; }
  std::shared_ptr<const image::FloatVolume> classifiedMap() const { return classified_; }
  void fillPolygon(bool erase);
  void pastePolygonOnNextSlice();
  void moveCursor(const Index3& voxel);  // the linked crosshair to a voxel, every view following
  FilterPanel* filterPanel() const { return filterPanel_; }
  SnakePanel* snakePanel() const { return snakePanel_; }
  LabelPanel* labelPanel() const { return labelPanel_; }
  ToolPanel* toolPanel() const { return toolPanel_; }
  SnakeRunner* snakeRunner() const { return runner_; }
  bool busy() const { return jobs_->busy(); }  // a scan load, filter, surface, TetGen or export job runs or waits
  document::Settings currentSettings() const;  // the panels' parameters, as the project stores them

  // Meshing (MainWindowMesh.cpp).
  MeshPanel* meshPanel() const { return meshPanel_; }
  void makeSurfaces();  // jobs, with the mesh panel's parameters
  void makeTets();
  // `then` runs once the surfaces are made.
  void makeSurfacesWith(const std::vector<uint8_t>& labels, const surface::SurfaceParams& params, double tetSizeMm,
                        std::function<void()> then = {});
  void makeTetsWith(const volmesh::TetParams& params);
  bool exportMeshesTo(const pipeline::ExportParams& params);
  void exportMeshesInteractively();  // the export dialog, then the job
  const surface::LabelSurfaces& surfaces() const { return surfaces_; }
  const surface::LabelSurfaces& failedSurfaces() const { return failedSurfaces_; }
  std::shared_ptr<const pipeline::TetResult> tets() const { return tets_; }
  const std::optional<pipeline::ExportParams>& lastExport() const { return lastExport_; }
  int32_t pickedElement() const { return pickedElement_; }
  QString tetgenWorker() const;

  const document::ProjectState& state() const { return doc_.state(); }
  Status saveProjectAs(const QString& folder);
  // The session as a recipe from the scan to the deck (document::recipeFromProject, then the mesh
  // stages as the shown meshes were made); File > Save recipe writes it, exports carry it.
  Result<document::SessionRecipe> sessionRecipe() const;
  Status saveRecipe(const QString& path);
  // An expert's label map of this scan (on its grid as read, or the document's): a job; the label
  // panel then shows each label's Dice against it, kept up to date after every edit.
  bool loadReferenceLabels(const QString& path);
  void loadReferenceLabelsDialog();
  Status openProject(const QString& folder);
  // The state a killed session left in its journal, if any, and why it is partial (a damaged line,
  // an edit that does not replay), if it is; restoreState rebuilds it.
  struct Recovery {
    document::ProjectState state;
    QString warning;
  };
  std::optional<Recovery> pendingRecovery() const;
  void restoreState(const document::ProjectState& s, bool saved = false);  // saved: from a project on disk
  bool offerRecovery();  // at start-up: asks the user; true if a session was restored
  void journal(const nlohmann::json& record);  // a record that is not an undoable edit (document::Document::note)

 private:
  void buildMenus();
  void rememberProject(const QString& folder);
  void closeEvent(QCloseEvent* e) override;
  bool eventFilter(QObject* watched, QEvent* e) override;  // double-click: a view fills the window
  bool saveInteractively();  // to the project's folder, or one the user picks; false if not saved
  void autosave();
  void updateTitle();
  void dragEnterEvent(QDragEnterEvent* e) override;
  void dropEvent(QDropEvent* e) override;
  // For a folder holding several DICOM series: asks which one (nullopt = cancelled).
  std::optional<std::string> chooseSeries(const std::vector<io::DicomSeriesSummary>& series);
  void showWindowLevel();  // the 3D view and the histogram after the window/level changed
  Result<image::LabelVolume> referenceOnTheDocumentsGrid(image::LabelVolume reference) const;
  void updateReferenceDice();  // off the GUI thread, on a snapshot of the label map
  void showInfo(const io::ScanInfo& info);
  void updateHistogram();
  void buildSegmentationDocks();
  // An edit journalled and applied, then pushed on the undo stack; false (and said) when refused.
  bool perform(std::unique_ptr<document::Edit> edit);
  bool performed(const Status& st, const QString& what);  // the document's answer: pushed, or said
  void documentChanged(const document::Change& c);  // the document's listener: redraw, stale meshes
  void showLayers();           // the document's volume and label map in every view
  void mirrorHistory();        // the undo stack rebuilt from the document's history (after a replay)
  void refused(const Status& s);  // an edit the document refused, told in the status bar
  // The panels set from a project's settings (keys it does not hold stay as they are); returns them.
  document::Settings restoreSettings(const nlohmann::json& settings);
  void journalSettings();  // the panels' parameters that changed since the last record
  // A change of the document's settings, journalled first; false (and said) when refused.
  bool changeSettings(const std::function<void(document::Settings&)>& change);
  void schedulePreview();
  void updatePreview();
  void updateLabelColours();
  void updateBrushOutline();
  void showActiveTool();
  void buildGuideDock();
  void updateGuide();
  void showGuideStep(int step);
  // What the snake's status adds: why the last run stopped, when the user could not tell, and the
  // bubbles on no bone.
  QString snakeNotes() const;
  void snakeSettingsChanged();  // the contour restarts from the bubbles
  // The bubbles (indices) on no bone: with the thresholds as the snake's speed read off the scan at
  // once; with a classifier's map, the snake's finding once it started (the map is made then).
  std::vector<size_t> bubblesOffBone() const;
  std::vector<size_t> showBubblesOffBone();  // marked in the list and the views; returned
  void ensureSnakeSession();
  image::Box roiOrScan() const;  // the ROI, or the whole scan without one
  QWidget* buildClassifierPanel();
  bool classifiedMapIsCurrent(const image::Box& box) const;  // classified_ is the model's map of box on this scan
  void keepClassifiedMap(image::FloatVolume map, const image::Box& box, std::shared_ptr<const image::ScanVolume> scan);
  void classifyForOverlay();  // a job: the model's map of the ROI, then shown
  // How the snake's speed is made on the ROI, and the recipe stage that makes the same.
  struct SnakeSpeed {
    std::function<Result<segmentation::SpeedSource>()> make;
    nlohmann::json stage;
  };
  Result<SnakeSpeed> snakeSpeed(const image::Box& box) const;
  void showSnakeFrame(const SnakeFrame& f);
  int viewIndex(const QObject* view) const;
  LabelTool& toolOf(int view) const;  // the tool a slice view has on
  void buildMeshDock();
  // A job of the one queue (JobRunner): `work` runs off the GUI thread (its result: an error message
  // or ""), `done` on it afterwards, only when it succeeded; `always` however it ends; `prepare` on
  // it when the job starts, once the jobs before it are done.
  bool startJob(const QString& what, std::function<QString(TaskContext&)> work, std::function<void()> done,
                std::function<void()> always = {}, std::function<void()> prepare = {});
  void restoreProject(const document::ProjectState& s);  // on the scan just opened; a job
  void setInputEnabled(bool enabled);
  void remakeMeshes(const document::Meshed& meshed);     // the meshes a project was saved with, as jobs
  void showMeshSurfaces();
  void dropTets();  // the tetrahedra of surfaces no longer shown: gone from the view, panel and exports
  // A surface recipe that failed: what it made shown in the stage table, report and 3D view.
  void showFailedSurfaces(surface::LabelSurfaces failed, const QString& error);
  void updateQualityHistogram(bool keepSelection = false);
  void selectElementsByQuality(double lo, double hi);
  void showPickedElement(int32_t element);

  document::Document doc_;
  io::ScanInfo info_;
  Geometry scanGrid_;           // the scan's grid as read, before any crop (Save recipe works in world mm)
  nlohmann::json snakeFrom_;    // what the running snake started from: {"roi", "stages"}
  FilterPanel* filterPanel_ = nullptr;
  SnakePanel* snakePanel_ = nullptr;
  LabelPanel* labelPanel_ = nullptr;
  ToolPanel* toolPanel_ = nullptr;
  SnakeRunner* runner_ = nullptr;
  ClassifierPanel* classifierPanel_ = nullptr;
  std::shared_ptr<const image::FloatVolume> classified_;  // the classifier's map of classifiedBox_
  image::Box classifiedBox_;
  std::weak_ptr<const image::ScanVolume> classifiedScan_;  // the layer it was made on
  bool classifying_ = false;                              // classifyForOverlay's job is queued or runs
  image::StretchParams stretch_;
  std::vector<pipeline::Stage> presetCleanup_;  // the clean-up stages of the last preset applied
  std::vector<segmentation::Bubble> bubbles_;
  bool restoringBubbles_ = false;
  std::optional<Geometry> shownGrid_;  // the grid the views show (showLayers keeps the ROI on it)
  Index3 cursorBeforeClick_{0, 0, 0};  // the crosshair before a view's last press (a double-click keeps it)
  QElapsedTimer lastViewPress_;
  int bubbleGesture_ = 0;
  std::weak_ptr<ParkedSnake> parkedSnake_;  // the one parked snake (a ROI's level set)
  int selectedBubble_ = -1;
  std::vector<std::unique_ptr<LabelTool>> tools_;  // in the order of widgets::SliceTool
  PolygonTool* polygonTool_ = nullptr;              // one of tools_
  QTimer* previewTimer_ = nullptr;
  int previewGeneration_ = 0;
  QTimer* settingsTimer_ = nullptr;
  MeshPanel* meshPanel_ = nullptr;
  surface::LabelSurfaces surfaces_;
  surface::LabelSurfaces failedSurfaces_;  // the last recipe's result as far as it got, when it failed
  std::shared_ptr<const pipeline::TetResult> tets_;
  // The parameters the shown surfaces and tetrahedra were made with ({"surface", "tetgen"}), which
  // the panels may since have left: saved with the settings so a replay makes the same meshes.
  document::Meshed meshedWith_;
  std::shared_ptr<const image::LabelVolume> referenceAsRead_;  // reference labels as loaded
  std::shared_ptr<const image::LabelVolume> reference_;        // and on the document's grid
  int diceGeneration_ = 0;                               // only the newest Dice count is shown
  std::shared_ptr<const volmesh::TetMesh> tetMesh_;
  std::shared_ptr<const std::vector<volmesh::ElementQuality>> quality_;
  pipeline::ExportParams exportParams_;
  std::optional<pipeline::ExportParams> lastExport_;
  int32_t pickedElement_ = -1;
  JobRunner* jobs_ = nullptr;
  bool loadingScan_ = false;
  widgets::SliceView* views_[3] = {};
  widgets::VolumeView3D* view3d_ = nullptr;
  QGridLayout* grid_ = nullptr;
  QStackedWidget* stack_ = nullptr;
  WelcomePage* welcome_ = nullptr;
  Layout layout_ = Layout::Grid2x2;
  int layoutView_ = 0;
  Layout layoutBeforeSingle_ = Layout::Grid2x2;
  QTableWidget* infoTable_ = nullptr;
  widgets::HistogramView* histogram_ = nullptr;
  QComboBox* histogramScope_ = nullptr;
  int histogramGeneration_ = 0;
  QDoubleSpinBox* lower_ = nullptr;
  QDoubleSpinBox* upper_ = nullptr;
  QDoubleSpinBox* smoothness_ = nullptr;
  QCheckBox* showRegion_ = nullptr;
  QComboBox* preset_ = nullptr;
  QUndoStack* undo_ = nullptr;
  widgets::ViewState* viewState_ = nullptr;  // the crosshair, window/level and ROI every slice view shows
  QString projectPath_;
  bool replaying_ = false;   // a project is being rebuilt: view and panel changes are not journalled
  bool mirroring_ = false;   // the undo stack is being rebuilt: its commands leave the document alone
  std::optional<document::ProjectState> afterLoad_;  // crops etc. to apply once the scan is loaded
  bool afterLoadIsSaved_ = false;                     // it came from a saved project (not a recovery)
  QTimer* viewStateTimer_ = nullptr;                  // journals ROI and window/level once they settle
  QLabel* readout_ = nullptr;
  QLabel* toolIndicator_ = nullptr;
  GuidePanel* guide_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QPushButton* cancel_ = nullptr;
  // A scan load's result, handed over by pointer.
  struct ScanJobResult {
    Result<io::Scan> scan = badInput("");
    std::vector<io::DicomSeriesSummary> series;  // set instead when a folder holds several series
  };
};

}  // namespace osteo::app
