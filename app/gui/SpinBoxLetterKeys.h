#pragma once
// Tool keys wherever the focus is in the window. The tools' actions are window shortcuts, but a spin
// box with the focus would take a letter as typing (and reject it: it holds a number), so a plain
// letter that is one of the actions' keys, typed into a spin box, triggers the action instead. Text
// fields (a file name, a label's name) keep their letters. Installed on the application.
#include <QList>
#include <QObject>

class QAction;

namespace osteo::app {

class SpinBoxLetterKeys : public QObject {
 public:
  SpinBoxLetterKeys(QList<QAction*> actions, QObject* parent);
  bool eventFilter(QObject* watched, QEvent* e) override;

 private:
  QList<QAction*> actions_;
};

}  // namespace osteo::app
