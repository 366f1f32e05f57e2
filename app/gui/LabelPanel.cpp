#include "LabelPanel.h"

#include <QColorDialog>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QIcon>
#include <QMenu>
#include <QPixmap>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

namespace osteo::app {

LabelPanel::LabelPanel(QWidget* parent) : QWidget(parent), table_(segmentation::LabelTable::bones()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  list_ = new QTableWidget(0, 5);
  list_->setObjectName("labels");
  list_->setHorizontalHeaderLabels({tr("Show"), tr("Colour"), tr("Name"), tr("Opacity %"), tr("Dice")});
  list_->horizontalHeaderItem(4)->setToolTip(tr("Overlap with the reference labels (File > Load reference labels)"));
  list_->setColumnHidden(4, true);
  list_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  list_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Fixed);
  list_->horizontalHeader()->resizeSection(1, 48);
  list_->horizontalHeader()->setSectionResizeMode(2, QHeaderView::Stretch);
  list_->horizontalHeader()->setSectionResizeMode(3, QHeaderView::ResizeToContents);
  list_->horizontalHeader()->setSectionResizeMode(4, QHeaderView::ResizeToContents);
  list_->verticalHeader()->hide();
  list_->setSelectionBehavior(QAbstractItemView::SelectRows);
  list_->setSelectionMode(QAbstractItemView::SingleSelection);
  list_->setToolTip(tr("The selected label is the one painted; double-click a colour to change it, a name to rename it"));
  layout->addWidget(list_);
  auto* row = new QHBoxLayout;
  auto* add = new QPushButton(tr("Add label"));
  add->setToolTip(tr("A new label with the next free value"));
  connect(add, &QPushButton::clicked, this, &LabelPanel::addLabel);
  merge_ = new QPushButton(tr("Merge into"));
  merge_->setObjectName("merge-label");
  merge_->setToolTip(tr("The active label's voxels and bubbles become the label chosen here (one bone that took two "
                        "labels, as suggested bubbles may give a long bone), undoable"));
  auto* into = new QMenu(merge_);
  into->setObjectName("merge-label-menu");
  merge_->setMenu(into);
  connect(into, &QMenu::aboutToShow, this, [this, into] {
    into->clear();
    const uint8_t active = activeLabel();
    for (const auto& l : table_.labels)
      if (l.value != active) {
        QPixmap swatch(12, 12);
        swatch.fill(QColor(l.color[0], l.color[1], l.color[2]));
        into->addAction(QIcon(swatch), QString::fromStdString(l.name), this, [this, v = l.value] { emit mergeRequested(v); });
      }
  });
  drawOver_ = new QComboBox;
  drawOver_->setObjectName("draw-over");
  drawOver_->setToolTip(tr("Draw over: which voxels painting, polygons and Finish may change"));
  row->addWidget(add);
  row->addWidget(merge_);
  row->addWidget(new QLabel(tr("Draw over")));
  row->addWidget(drawOver_, 1);
  layout->addLayout(row);
  connect(list_, &QTableWidget::cellDoubleClicked, this, [this](int r, int c) {
    if (c != 1) return;
    const auto& rgb = table_.labels[size_t(r)].color;
    const QColor chosen = QColorDialog::getColor(QColor(rgb[0], rgb[1], rgb[2]), this, tr("Label colour"));
    if (chosen.isValid()) setColour(r, chosen);
  });
  connect(list_, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
    if (refreshing_) return;
    auto& l = table_.labels[size_t(item->row())];
    if (item->column() == 0) l.visible = item->checkState() == Qt::Checked;
    else if (item->column() == 2) l.name = item->text().toStdString();
    else return;
    refreshDrawOver();
    emit tableChanged();
  });
  connect(list_, &QTableWidget::currentCellChanged, this, [this](int r, int, int previous) {
    if (!refreshing_ && r != previous) emit activeChanged();
  });
  connect(drawOver_, &QComboBox::currentIndexChanged, this, [this] {
    if (!refreshing_) emit drawRuleChanged();
  });
  refresh();
  list_->setCurrentCell(0, 2);
}

void LabelPanel::refresh() {
  refreshing_ = true;
  const int current = list_->currentRow();
  list_->setRowCount(int(table_.labels.size()));
  for (int r = 0; r < int(table_.labels.size()); ++r) {
    const auto& l = table_.labels[size_t(r)];
    auto* show = new QTableWidgetItem;
    show->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    show->setCheckState(l.visible ? Qt::Checked : Qt::Unchecked);
    list_->setItem(r, 0, show);
    auto* colour = new QTableWidgetItem;
    colour->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    colour->setBackground(QColor(l.color[0], l.color[1], l.color[2]));
    list_->setItem(r, 1, colour);
    list_->setItem(r, 2, new QTableWidgetItem(QString::fromStdString(l.name)));
    auto* opacity = new QSpinBox;
    opacity->setRange(0, 100);
    opacity->setValue(int(std::lround(l.opacity * 100)));
    opacity->setToolTip(tr("Opacity of the label in the slice views (%)"));
    connect(opacity, &QSpinBox::valueChanged, this, [this, r](int v) {
      table_.labels[size_t(r)].opacity = v / 100.0;
      emit tableChanged();
    });
    list_->setCellWidget(r, 3, opacity);
    auto* dice = new QTableWidgetItem;
    dice->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    list_->setItem(r, 4, dice);
  }
  showDice();
  if (current >= 0 && current < list_->rowCount()) list_->setCurrentCell(current, 2);
  // Every label at once up to kRowsShown (the seven bones, a neck's twenty-odd scroll): the panel
  // beneath scrolls in its dock instead of squeezing the list to five rows.
  const int rows = std::min(list_->rowCount(), kRowsShown);
  list_->setMinimumHeight(list_->horizontalHeader()->sizeHint().height() + rows * list_->verticalHeader()->defaultSectionSize() +
                          2 * list_->frameWidth());
  refreshing_ = false;
  refreshDrawOver();
}

void LabelPanel::refreshDrawOver() {
  refreshing_ = true;
  const int current = drawOver_->currentIndex();
  drawOver_->clear();
  drawOver_->addItem(tr("All labels"));
  drawOver_->addItem(tr("Unlabeled voxels only"));
  for (const auto& l : table_.labels) drawOver_->addItem(tr("Only %1").arg(QString::fromStdString(l.name)));
  drawOver_->setCurrentIndex(std::max(0, std::min(current, drawOver_->count() - 1)));
  refreshing_ = false;
}

void LabelPanel::setDice(std::map<uint8_t, double> dice) {
  if (dice.empty()) diceBefore_.clear();
  for (const auto& [label, value] : dice)
    if (const auto was = dice_.find(label); was != dice_.end() && std::abs(was->second - value) >= 0.0005)
      diceBefore_[label] = was->second;  // as shown: a change below the third decimal is none
  dice_ = std::move(dice);
  list_->setColumnHidden(4, dice_.empty());
  showDice();  // after every edit: only the column's texts, not the rows' widgets
}

void LabelPanel::showDice() {
  const bool was = refreshing_;
  refreshing_ = true;  // not a rename
  for (int r = 0; r < list_->rowCount(); ++r) {
    const uint8_t label = table_.labels[size_t(r)].value;
    const auto d = dice_.find(label);
    const auto before = diceBefore_.find(label);
    QTableWidgetItem* item = list_->item(r, 4);
    if (d == dice_.end()) {
      item->setText("-");
      item->setToolTip(tr("Not in the reference labels"));
    } else if (before == diceBefore_.end()) {
      item->setText(QString::number(d->second, 'f', 3));
      item->setToolTip(tr("Dice against the reference labels"));
    } else {
      const double change = d->second - before->second;
      item->setText(QString("%1 (%2%3)").arg(d->second, 0, 'f', 3).arg(change > 0 ? "+" : "-").arg(std::abs(change), 0, 'f', 3));
      item->setToolTip(tr("Dice against the reference labels; %1 before the last edit that changed it")
                           .arg(before->second, 0, 'f', 3));
    }
  }
  refreshing_ = was;
}

void LabelPanel::setTable(const segmentation::LabelTable& t) {
  table_ = t;
  refresh();
}

uint8_t LabelPanel::activeLabel() const {
  const int r = list_->currentRow();
  return r >= 0 && r < int(table_.labels.size()) ? table_.labels[size_t(r)].value : 0;
}

void LabelPanel::setActiveLabel(uint8_t value) {
  for (int r = 0; r < int(table_.labels.size()); ++r)
    if (table_.labels[size_t(r)].value == value) list_->setCurrentCell(r, 2);
}

segmentation::DrawRule LabelPanel::drawRule() const {
  const int i = drawOver_->currentIndex();
  if (i <= 0) return {segmentation::DrawOver::All, 0};
  if (i == 1) return {segmentation::DrawOver::Unlabeled, 0};
  return {segmentation::DrawOver::OneLabel, table_.labels[size_t(i - 2)].value};
}

void LabelPanel::setDrawRule(const segmentation::DrawRule& r) {
  int index = r.mode == segmentation::DrawOver::All ? 0 : 1;
  if (r.mode == segmentation::DrawOver::OneLabel)
    for (size_t i = 0; i < table_.labels.size(); ++i)
      if (table_.labels[i].value == r.only) index = int(i) + 2;
  const QSignalBlocker block(drawOver_);
  drawOver_->setCurrentIndex(index);
}

uint8_t LabelPanel::addLabel() {
  uint8_t next = 1;
  for (const auto& l : table_.labels) next = std::max<uint8_t>(next, uint8_t(l.value + 1));
  if (next == 0) return 0;  // all 255 used
  // Golden-angle hues keep new labels distinct from each other; reds and oranges are skipped, they
  // read as the red bone-probability overlay.
  int hue = int(next * 137.5) % 360;
  while (hue < kOverlayClearance || hue > 360 - kOverlayClearance) hue = (hue + 137) % 360;
  const QColor c = QColor::fromHsv(hue, 200, 230);
  table_.labels.push_back({next, "label " + std::to_string(next), {uint8_t(c.red()), uint8_t(c.green()), uint8_t(c.blue())}});
  refresh();
  list_->setCurrentCell(list_->rowCount() - 1, 2);
  emit tableChanged();
  return next;
}

void LabelPanel::setColour(int row, const QColor& c) {
  table_.labels[size_t(row)].color = {uint8_t(c.red()), uint8_t(c.green()), uint8_t(c.blue())};
  refresh();
  emit tableChanged();
}

}  // namespace osteo::app
