#include "HelpDialogs.h"

#include <QAction>
#include <QDialogButtonBox>
#include <QHeaderView>
#include <QMenu>
#include <QTableWidget>
#include <QVBoxLayout>

#include "export/Provenance.h"

namespace osteo::app {

QString aboutText() {
  return QObject::tr("<h2>OsteoMesh %1</h2><p>CT scans of limbs to finite-element-ready bone meshes: enhancement, "
                     "region-competition segmentation with manual correction, watertight surfaces, TetGen tetrahedra "
                     "and an Abaqus/CalculiX deck.</p><p>Built with Qt %2 and %3.</p>")
      .arg(OSTEO_VERSION, qVersion(), QString::fromStdString(exporter::libraryVersions()));
}

QList<QAction*> actionsWithShortcuts(const QList<QAction*>& menus, const QList<QAction*>& extra) {
  QList<QAction*> out;
  std::function<void(const QList<QAction*>&)> walk = [&](const QList<QAction*>& actions) {
    for (QAction* a : actions) {
      if (a->menu()) walk(a->menu()->actions());
      else if (!a->shortcut().isEmpty()) out << a;
    }
  };
  walk(menus);
  walk(extra);
  return out;
}

ShortcutsDialog::ShortcutsDialog(const QList<QAction*>& actions, QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Keyboard and mouse shortcuts"));
  auto* layout = new QVBoxLayout(this);
  // The views' own bindings (SliceView, VolumeView3D), then every shortcut of the menus and tools.
  const std::pair<QString, QString> kMouse[] = {
      {tr("Left click / drag (slice view)"), tr("Move the crosshair; with a tool: paint, add a vertex, place a bubble")},
      {tr("Wheel, Up/Down, PageUp/PageDown"), tr("Previous/next slice (10 with PageUp/PageDown)")},
      {tr("Ctrl + wheel"), tr("Zoom")},
      {tr("Middle drag"), tr("Pan")},
      {tr("Right drag"), tr("Window (horizontal) and level (vertical)")},
      {tr("Shift + left drag"), tr("Draw the box ROI, or move the edge it starts on")},
      {tr("Shift + wheel (tool)"), tr("Brush size, or the selected bubble's radius")},
      {tr("Return / Escape / Delete (tool)"), tr("Fill the polygon / drop it / remove its last vertex or the bubble")},
      {tr("Double-click a view"), tr("That view fills the window (and back)")},
      {tr("Left drag (3D view)"), tr("Rotate; a click without dragging picks a mesh element")},
      {tr("Ctrl + left drag (3D view)"), tr("Move the selected clipping plane along its normal")}};
  table_ = new QTableWidget(int(std::size(kMouse)) + int(actions.size()), 2);
  table_->setObjectName("shortcuts");
  table_->setHorizontalHeaderLabels({tr("Keys or mouse"), tr("Does")});
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  int row = 0;
  for (const auto& [keys, does] : kMouse) {
    table_->setItem(row, 0, new QTableWidgetItem(keys));
    table_->setItem(row++, 1, new QTableWidgetItem(does));
  }
  for (QAction* a : actions) {
    table_->setItem(row, 0, new QTableWidgetItem(a->shortcut().toString(QKeySequence::NativeText)));
    table_->setItem(row++, 1, new QTableWidgetItem(a->text().remove('&')));
  }
  table_->resizeColumnToContents(0);
  layout->addWidget(table_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);
  resize(620, 560);
}

}  // namespace osteo::app
