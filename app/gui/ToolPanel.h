#pragma once
// The manual-correction tools: navigate, paintbrush, polygon and bubble placement; the brush's
// mode (paint or erase), shape (round or square), size (voxels or mm) and 2D disc or 3D sphere; the
// polygon's Fill, Erase inside, Paste onto the next slice, Clear and Split through all slices; and the clean-up actions on the
// active label: fill holes per slice, keep the largest component, solidify (the whole bone), and split
// it in two at the crosshair's axial plane; and on every label: split at joints, trim the edges.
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
  segmentation::SolidifyParams solidifyParams() const;
  segmentation::EdgeTrimParams trimParams(uint8_t activeLabel) const;  // every label, or the active one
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
  QCheckBox* trimActiveOnly_ = nullptr;
};

}  // namespace osteo::app
