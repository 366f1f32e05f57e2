#include "SpinBoxLetterKeys.h"

#include <QAbstractSpinBox>
#include <QAction>
#include <QKeyEvent>
#include <QLineEdit>

namespace osteo::app {

SpinBoxLetterKeys::SpinBoxLetterKeys(QList<QAction*> actions, QObject* parent) : QObject(parent), actions_(std::move(actions)) {}

bool SpinBoxLetterKeys::eventFilter(QObject* watched, QEvent* e) {
  if (e->type() != QEvent::ShortcutOverride && e->type() != QEvent::KeyPress) return false;
  auto* w = qobject_cast<QWidget*>(watched);
  const bool spinBox = qobject_cast<QAbstractSpinBox*>(w) ||
                       (qobject_cast<QLineEdit*>(w) && qobject_cast<QAbstractSpinBox*>(w->parentWidget()));
  if (!spinBox) return false;
  const auto* k = static_cast<QKeyEvent*>(e);
  if (k->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::MetaModifier)) return false;
  for (QAction* a : actions_)
    if (a->isEnabled() && a->shortcut() == QKeySequence(k->key())) {
      // The override is swallowed so the shortcut fires; a key press that still arrives triggers it here.
      if (e->type() == QEvent::KeyPress) a->trigger();
      return true;
    }
  return false;
}

}  // namespace osteo::app
