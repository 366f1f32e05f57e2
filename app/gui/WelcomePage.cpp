#include "WelcomePage.h"

#include <QFileInfo>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QSettings>
#include <QVBoxLayout>

namespace osteo::app {

WelcomePage::WelcomePage(QWidget* parent) : QWidget(parent) {
  auto* outer = new QVBoxLayout(this);
  outer->addStretch(1);
  auto* column = new QWidget;
  column->setMaximumWidth(520);
  auto* layout = new QVBoxLayout(column);
  auto* title = new QLabel(tr("<h1>OsteoMesh</h1><p>From a CT scan of a limb to finite-element-ready bone meshes: "
                              "load, enhance, segment with the snake, correct, mesh and export a deck CalculiX solves.</p>"));
  title->setWordWrap(true);
  layout->addWidget(title);
  auto button = [&](const char* name, const QString& text, const QString& tip, void (WelcomePage::*signal)()) {
    auto* b = new QPushButton(text);
    b->setObjectName(name);
    b->setToolTip(tip);
    b->setMinimumHeight(34);
    connect(b, &QPushButton::clicked, this, signal);
    layout->addWidget(b);
  };
  button("welcome-phantom", tr("Open the bundled phantom (a lower leg, with its ground truth)"),
         tr("A procedural CT of a lower leg: try every step without a scan of your own"), &WelcomePage::phantomRequested);
  button("welcome-dicom", tr("Open DICOM folder..."), tr("A folder of DICOM slices (several series: you choose one)"),
         &WelcomePage::dicomFolderRequested);
  button("welcome-scan", tr("Open scan file..."), tr("NIfTI, NRRD, MetaImage, Analyze or a DICOM file"), &WelcomePage::scanFileRequested);
  button("welcome-project", tr("Open project..."), tr("A NAME.osteo project folder: the scan and every edit on it"),
         &WelcomePage::projectRequested);
  layout->addWidget(new QLabel(tr("Recent projects and scans:")));
  recent_ = new QListWidget;
  recent_->setObjectName("welcome-recent");
  recent_->setToolTip(tr("Double-click to open"));
  layout->addWidget(recent_);
  connect(recent_, &QListWidget::itemActivated, this, [this](QListWidgetItem* item) {
    emit recentChosen(item->data(Qt::UserRole).toString(), item->data(Qt::UserRole + 1).toBool());
  });
  auto* row = new QHBoxLayout;
  row->addStretch(1);
  row->addWidget(column, 2);
  row->addStretch(1);
  outer->addLayout(row);
  outer->addStretch(2);
  refreshRecent();
}

void WelcomePage::refreshRecent() {
  recent_->clear();
  const QSettings s;
  for (const auto& [key, project] : {std::pair{"recentProjects", true}, std::pair{"recent", false}})
    for (const QString& path : s.value(key).toStringList()) {
      auto* item = new QListWidgetItem((project ? tr("Project: ") : tr("Scan: ")) + QFileInfo(path).fileName() + "   " + path);
      item->setData(Qt::UserRole, path);
      item->setData(Qt::UserRole + 1, project);
      recent_->addItem(item);
    }
}

}  // namespace osteo::app
