#pragma once
// The workstation's undo stack follows the document's history (document::Document): one command per
// edit, pushed once the document has journalled and applied it; undo and redo go back to the document.
#include <QUndoCommand>

namespace osteo::app {

class MainWindow;

class DocumentCommand : public QUndoCommand {
 public:
  DocumentCommand(MainWindow* w, const QString& text) : QUndoCommand(text), w_(w) {}
  void undo() override;
  void redo() override;

 private:
  MainWindow* w_;
  bool first_ = true;  // pushed after the document applied the edit
};

}  // namespace osteo::app
