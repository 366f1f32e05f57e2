// osteomesh: the workstation. With a scan path it opens that scan; without one, the bundled phantom.
#include <QApplication>

#include "MainWindow.h"
#include "VtkRenderWidget.h"
#include "phantom/LimbPhantom.h"

int main(int argc, char** argv) {
  osteo::widgets::VtkRenderWidget::setDefaultSurfaceFormat();  // before QApplication (VTK's GL needs)
  QApplication app(argc, argv);
  QApplication::setOrganizationName("OsteoMesh");
  QApplication::setApplicationName("OsteoMesh");
  osteo::app::MainWindow w;
  w.show();
  const QStringList args = app.arguments();
  if (args.size() > 1) {
    w.openScan(args[1]);
  } else if (!w.offerRecovery()) {  // declining a recovery opens the phantom too
    w.openPhantom();
  }
  return app.exec();
}
