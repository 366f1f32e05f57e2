#pragma once
// The first page of the workstation before a scan is open: the bundled phantom, Open DICOM folder,
// Open scan file, Open project, and the recent scans and projects (double-click or Return opens one).
#include <QWidget>

class QListWidget;

namespace osteo::app {

class WelcomePage : public QWidget {
  Q_OBJECT
 public:
  explicit WelcomePage(QWidget* parent = nullptr);
  void refreshRecent();  // from QSettings: "recent" (scans) and "recentProjects"
  QListWidget* recentList() const { return recent_; }

 signals:
  void phantomRequested();
  void dicomFolderRequested();
  void scanFileRequested();
  void projectRequested();
  void recentChosen(const QString& path, bool project);

 private:
  QListWidget* recent_ = nullptr;
};

}  // namespace osteo::app
