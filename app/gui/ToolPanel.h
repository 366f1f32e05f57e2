#pragma once
// The manual-correction tools: navigate, paintbrush, polygon and bubble placement; the brush's
// mode (paint or erase), shape (round or square), size (voxels or mm) and 2D disc or 3D sphere; the
// polygon's Fill, Erase inside, Paste onto the next slice, Clear and Split through all slices; and the
// clean-up actions on every label (or, checked so, on the active one only): fill holes per slice, keep
// the largest component, solidify (the whole bone), trim the edges; on every label, split at joints;
// on the active label, split it in two at the crosshair's axial plane. A preset sets the solidify and
// trim parameters it runs with.
#include <QWidget>

#include <memory>
#include <vector>

#include "SliceView.h"
#include "tools/LabelTool.h"
#include "segmentation/Brush.h"
#include "segmentation/EdgeTrim.h"
#include "segmentation/Solidify.h"

class QButtonGroup;
class QComboBox;
class QDoubleSpinBox;
class QCheckBox;
class QPushButton;

namespace osteo::app {

class ToolPanel : public QWidget {
  Q_OBJECT
 public:
  // One button per tool, in the order of widgets::SliceTool.
  explicit ToolPanel(const std::vector<std::unique_ptr<LabelTool>>& tools, QWidget* parent = nullptr);
  widgets::SliceTool tool() const;
  void setTool(widgets::SliceTool t);
  segmentation::BrushShape brush() const;
  bool erasing() const;
  void setErasing(bool erase);
  QDoubleSpinBox* sizeBox() const { return size_; }
  // Each clean-up's stage: for every label, or for the active one only.
  std::vector<int> cleanupLabels(uint8_t activeLabel) const;
  segmentation::SolidifyParams solidifyParams(uint8_t activeLabel) const;
  segmentation::EdgeTrimParams trimParams(uint8_t activeLabel) const;
  // A preset's solidify and (first) trim stage, for the buttons to run as the preset's recipe does.
  void setCleanupParams(const segmentation::SolidifyParams& solidify, const segmentation::EdgeTrimParams& trim);
  // "Clean up as the preset": enabled with the preset's stages named in its tooltip, or disabled (none).
  void setPresetCleanup(const QStringList& stages);
  QPushButton* button(const QString& name) const;  // by object name, for tests

 signals:
  void toolChanged();
  void brushChanged();
  void polygonFill(bool erase);
  void polygonPaste();
  void polygonClear();
  void polygonSplit();
  void fillHoles();
  void keepLargest();
  void solidify();
  void splitAbove();
  void splitJoints();
  void trimEdges();
  void presetCleanup();

 private:
  QButtonGroup* tools_ = nullptr;
  QComboBox* mode_ = nullptr;
  QComboBox* shape_ = nullptr;
  QDoubleSpinBox* size_ = nullptr;
  QComboBox* units_ = nullptr;
  QCheckBox* sphere_ = nullptr;
  QDoubleSpinBox* closing_ = nullptr;
  QDoubleSpinBox* rim_ = nullptr;
  QDoubleSpinBox* trimFraction_ = nullptr;
  QCheckBox* trimTissues_ = nullptr;
  QCheckBox* activeOnly_ = nullptr;
  QPushButton* presetCleanup_ = nullptr;
  segmentation::SolidifyParams solidify_;  // its fills as the last preset set them; the wrap and rim from the boxes
  segmentation::EdgeTrimParams trim_;      // its reach and depth as the last preset set them
};

}  // namespace osteo::app
