#include "FilterPanel.h"

#include <QComboBox>
#include <QCoreApplication>
#include <QHBoxLayout>
#include <QListWidget>
#include <QMenu>
#include <QPushButton>
#include <QToolButton>
#include <QVBoxLayout>

#include "ParamForm.h"

namespace osteo::app {

QString filterName(const pipeline::FilterStage& s) {
  const std::string plane = nlohmann::json(pipeline::planeOf(s)).get<std::string>();
  return QString("%1 (%2)").arg(QCoreApplication::translate("FilterPanel", pipeline::filterName(s)), QString::fromStdString(plane));
}

FilterPanel::FilterPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  list_ = new QListWidget;
  list_->setObjectName("filter-chain");
  list_->setMaximumHeight(100);
  list_->setToolTip(tr("The filters, applied top to bottom"));
  layout->addWidget(list_);
  auto* buttons = new QHBoxLayout;
  auto* add = new QToolButton;
  add->setText(tr("Add"));
  add->setPopupMode(QToolButton::InstantPopup);
  auto* menu = new QMenu(add);
  for (const pipeline::FilterStage& kind : pipeline::filterKinds())
    menu->addAction(tr(pipeline::filterName(kind)), this, [this, kind] { addStage(kind); });
  add->setMenu(menu);
  add->setToolTip(tr("Append a filter stage (reference Table 9.5 defaults)"));
  auto* remove = new QPushButton(tr("Remove"));
  auto* up = new QPushButton(tr("Up"));
  auto* down = new QPushButton(tr("Down"));
  for (QWidget* w : {static_cast<QWidget*>(add), static_cast<QWidget*>(remove), static_cast<QWidget*>(up),
                     static_cast<QWidget*>(down)})
    buttons->addWidget(w);
  layout->addLayout(buttons);
  connect(remove, &QPushButton::clicked, this, [this] {
    const int row = list_->currentRow();
    if (row < 0) return;
    chain_.erase(chain_.begin() + row);
    refreshList(std::min(row, int(chain_.size()) - 1));
    emit chainChanged();
  });
  auto move = [this](int delta) {
    const int row = list_->currentRow(), to = row + delta;
    if (row < 0 || to < 0 || to >= int(chain_.size())) return;
    std::swap(chain_[size_t(row)], chain_[size_t(to)]);
    refreshList(to);
    emit chainChanged();
  };
  connect(up, &QPushButton::clicked, this, [move] { move(-1); });
  connect(down, &QPushButton::clicked, this, [move] { move(1); });
  form_ = new ParamForm;
  layout->addWidget(form_);
  connect(list_, &QListWidget::currentRowChanged, this, &FilterPanel::showStage);
  connect(form_, &ParamForm::changed, this, [this] {
    const int row = list_->currentRow();
    if (row < 0) return;
    std::visit([this](auto& p) { p = form_->value<std::decay_t<decltype(p)>>(); }, chain_[size_t(row)]);
    list_->item(row)->setText(filterName(chain_[size_t(row)]));
    emit chainChanged();
  });
  auto* previewRow = new QHBoxLayout;
  preview_ = new QComboBox;
  preview_->setObjectName("filter-preview");
  preview_->addItems({tr("Preview off"), tr("Preview: filtered"), tr("Preview: split")});
  preview_->setToolTip(tr("Live preview of the current slice in the view of the first stage's plane (axial for 3D)"));
  connect(preview_, &QComboBox::currentIndexChanged, this, [this] { emit previewModeChanged(); });
  previewRow->addWidget(preview_);
  layout->addLayout(previewRow);
  auto* applyRow = new QHBoxLayout;
  applyRoi_ = new QPushButton(tr("Apply to ROI"));
  applyVolume_ = new QPushButton(tr("Apply to volume"));
  applyRoi_->setToolTip(tr("Filter the voxels inside the box ROI (undoable)"));
  applyVolume_->setToolTip(tr("Filter the whole volume (undoable)"));
  connect(applyRoi_, &QPushButton::clicked, this, [this] { emit applyRequested(true); });
  connect(applyVolume_, &QPushButton::clicked, this, [this] { emit applyRequested(false); });
  applyRow->addWidget(applyRoi_);
  applyRow->addWidget(applyVolume_);
  layout->addLayout(applyRow);
  layout->addStretch(1);
}

void FilterPanel::setChain(const pipeline::FilterChain& chain) {
  chain_ = chain;
  refreshList(chain_.empty() ? -1 : 0);
}

void FilterPanel::addStage(const pipeline::FilterStage& s) {
  chain_.push_back(s);
  refreshList(int(chain_.size()) - 1);
  emit chainChanged();
}

void FilterPanel::refreshList(int select) {
  const QSignalBlocker block(list_);
  list_->clear();
  for (const auto& s : chain_) list_->addItem(filterName(s));
  list_->setCurrentRow(select);
  showStage(select);
}

void FilterPanel::showStage(int row) {
  if (row < 0 || row >= int(chain_.size())) {
    form_->clear();
    return;
  }
  std::visit([this](const auto& p) { form_->edit(p); }, chain_[size_t(row)]);
}

widgets::PreviewMode FilterPanel::previewMode() const { return widgets::PreviewMode(preview_->currentIndex()); }
void FilterPanel::setPreviewMode(widgets::PreviewMode m) { preview_->setCurrentIndex(int(m)); }

void FilterPanel::setBusy(bool busy) {
  applyRoi_->setEnabled(!busy);
  applyVolume_->setEnabled(!busy);
}

}  // namespace osteo::app
