#pragma once
// The classification presegmentation's panel (ITK-SNAP's classification mode), under the thresholds:
// where the snake's speed comes from (the thresholds or the classifier), the labels the "bone" and
// "not bone" strokes are painted in, with a button for each that takes up the brush in that label,
// the forest's size, Train (a job: the forest learns the strokes and its map becomes the overlay and
// the speed), Clear not-bone strokes, and what the last training did.
#include <QWidget>

#include "document/Settings.h"
#include "segmentation/LabelTable.h"

class QComboBox;
class QSpinBox;
class QPushButton;
class QLabel;

namespace osteo::app {

class ClassifierPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ClassifierPanel(QWidget* parent = nullptr);
  // The panel's fields over `base` (whose model it keeps).
  document::ClassifierSettings settings(const document::ClassifierSettings& base) const;
  void setSettings(const document::ClassifierSettings& s);  // does not emit
  void setTable(const segmentation::LabelTable& t);          // the labels the strokes may be painted in
  void setStatus(const QString& text);
  QComboBox* sourceBox() const { return source_; }
  QPushButton* button(const QString& name) const;  // by object name, for tests

 signals:
  void changed();                   // the source, a stroke label or the forest's size
  void paintRequested(bool bone);  // the brush, in the bone or the not-bone label
  void trainRequested();
  void clearStrokesRequested();

 private:
  void fillLabels(QComboBox* box, int value);
  segmentation::LabelTable table_;
  QComboBox* source_ = nullptr;
  QComboBox* bone_ = nullptr;
  QComboBox* notBone_ = nullptr;
  QSpinBox* trees_ = nullptr;
  QSpinBox* depth_ = nullptr;
  QLabel* status_ = nullptr;
};

}  // namespace osteo::app
