// osteomesh: the workstation. `osteomesh SCAN` opens a scan, `osteomesh PROJECT.osteo` a project,
// `osteomesh --phantom` the bundled phantom; without an argument it offers to recover a session that
// did not end cleanly, else shows the welcome page.
#include <QApplication>
#include <QFileInfo>
#include <QIcon>
#include <QMessageBox>

#include "MainWindow.h"
#include "base/Guard.h"
#include "io/QuietLibraries.h"
#include "VtkRenderWidget.h"

namespace {

// An exception escaping an event handler would end the session: it is shown, and the document,
// autosaved and journalled, stays open.
class GuardedApplication : public QApplication {
 public:
  using QApplication::QApplication;
  bool notify(QObject* receiver, QEvent* event) override {
    try {
      return QApplication::notify(receiver, event);
    } catch (...) {
      QMessageBox::critical(activeWindow(), QObject::tr("OsteoMesh"), QString::fromStdString(osteo::currentExceptionMessage()));
      return false;
    }
  }
};

}  // namespace

int main(int argc, char** argv) {
  osteo::widgets::VtkRenderWidget::setDefaultSurfaceFormat();  // before QApplication (VTK's GL needs)
  GuardedApplication app(argc, argv);
  osteo::io::quietLibraries();
  QApplication::setOrganizationName("OsteoMesh");
  QApplication::setApplicationName("OsteoMesh");
  osteo::app::MainWindow w;  // registers the icons
  QApplication::setWindowIcon(QIcon(":/icons/osteomesh.svg"));
  w.show();
  const QStringList args = app.arguments();
  if (args.size() > 1 && args[1] == "--phantom") {
    w.openPhantom();
  } else if (args.size() > 1) {
    const QFileInfo f(args[1]);
    const bool project = f.suffix() == "osteo" || f.fileName() == "project.json";
    if (!project) {
      w.openScan(args[1]);
    } else if (auto st = w.openProject(f.fileName() == "project.json" ? f.absolutePath() : args[1]); !st) {
      QMessageBox::warning(&w, QObject::tr("Cannot open project"), QString::fromStdString(st.error().message));
    }
  } else {
    w.offerRecovery();
  }
  return app.exec();
}
