#pragma once
// Help menu dialogs: About (OsteoMesh's version and the libraries it was built with) and the
// keyboard and mouse shortcuts, listed from the window's own actions so the list cannot go stale.
#include <QDialog>
#include <QList>
#include <QString>

class QAction;
class QTableWidget;

namespace osteo::app {

QString aboutText();

class ShortcutsDialog : public QDialog {
  Q_OBJECT
 public:
  ShortcutsDialog(const QList<QAction*>& actions, QWidget* parent = nullptr);
  QTableWidget* table() const { return table_; }

 private:
  QTableWidget* table_ = nullptr;
};

// Every action under `menus` and `extra`, with a shortcut, menus first.
QList<QAction*> actionsWithShortcuts(const QList<QAction*>& menus, const QList<QAction*>& extra);

}  // namespace osteo::app
