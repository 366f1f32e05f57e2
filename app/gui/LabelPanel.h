#pragma once
// The label list (the seven bones by default, in distinct colours): the active label is the
// selected row; each has a visibility box, a colour (double-click to change it), an editable name
// and an opacity, and with reference labels loaded its Dice against them. Add creates the next
// label; Merge into gives the active label's voxels and bubbles to another. The draw-over rule
// decides which voxels painting may change: all, unlabeled only, or one chosen label.
#include <QWidget>
#include <map>

#include "segmentation/LabelEdit.h"
#include "segmentation/LabelTable.h"

class QTableWidget;
class QComboBox;
class QPushButton;

namespace osteo::app {

class LabelPanel : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kOverlayClearance = 50;  // degrees of hue a new label keeps from the overlay's red
  static constexpr int kRowsShown = 12;          // label rows shown before the list scrolls
  explicit LabelPanel(QWidget* parent = nullptr);
  const segmentation::LabelTable& table() const { return table_; }
  void setTable(const segmentation::LabelTable& t);  // does not emit
  // The Dice of each label against the reference labels, in a column of its own (empty: hidden),
  // with the change the last edit that moved it made (each step's effect on each bone).
  void setDice(std::map<uint8_t, double> dice);
  const std::map<uint8_t, double>& dice() const { return dice_; }
  uint8_t activeLabel() const;
  void setActiveLabel(uint8_t value);
  segmentation::DrawRule drawRule() const;
  void setDrawRule(const segmentation::DrawRule& r);
  QTableWidget* tableWidget() const { return list_; }
  QComboBox* drawOverBox() const { return drawOver_; }
  QPushButton* mergeButton() const { return merge_; }
  uint8_t addLabel();  // the value added, 0 when all 255 are used
  void setColour(int row, const QColor& c);

 signals:
  void tableChanged();  // names, colours, visibility, opacity, labels added
  void activeChanged();
  void drawRuleChanged();
  void mergeRequested(uint8_t into);  // the active label into label `into`

 private:
  void refresh();
  void refreshDrawOver();
  void showDice();
  segmentation::LabelTable table_;
  std::map<uint8_t, double> dice_;
  std::map<uint8_t, double> diceBefore_;  // each label's Dice before the last edit that changed it
  QTableWidget* list_ = nullptr;
  QComboBox* drawOver_ = nullptr;
  QPushButton* merge_ = nullptr;
  bool refreshing_ = false;
};

}  // namespace osteo::app
