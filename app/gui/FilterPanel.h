#pragma once
// The enhance-and-restore panel (reference ch. 5): the filter chain as a list (add, remove, move up
// and down), the selected stage's parameters as a generated form (its plane included), how the
// live preview shows (off, filtered, split) and Apply to the ROI or to the volume.
#include <QWidget>

#include "SliceView.h"
#include "pipeline/FilterChain.h"

class QListWidget;
class QComboBox;
class QPushButton;

namespace osteo::app {

class ParamForm;

class FilterPanel : public QWidget {
  Q_OBJECT
 public:
  explicit FilterPanel(QWidget* parent = nullptr);
  const pipeline::FilterChain& chain() const { return chain_; }
  void setChain(const pipeline::FilterChain& chain);  // does not emit chainChanged
  void addStage(const pipeline::FilterStage& s);
  widgets::PreviewMode previewMode() const;
  void setPreviewMode(widgets::PreviewMode m);
  ParamForm* form() const { return form_; }
  QListWidget* list() const { return list_; }
  void setBusy(bool busy);  // while a filter job runs, Apply is disabled

 signals:
  void chainChanged();
  void previewModeChanged();
  void applyRequested(bool roiOnly);

 private:
  void refreshList(int select);
  void showStage(int row);
  QListWidget* list_ = nullptr;
  ParamForm* form_ = nullptr;
  QComboBox* preview_ = nullptr;
  QPushButton* applyRoi_ = nullptr;
  QPushButton* applyVolume_ = nullptr;
  pipeline::FilterChain chain_;
};

QString filterName(const pipeline::FilterStage& s);

}  // namespace osteo::app
