#pragma once
// The workstation's undo stack follows the document's history (document::Document): one command per
// edit, pushed once the document has journalled and applied it; undo and redo go back to the document.
#include <QUndoCommand>
#include <memory>
#include <vector>

#include "segmentation/Bubble.h"
#include "segmentation/LabelTable.h"

namespace osteo::app {

class MainWindow;
struct ParkedSnake;

class DocumentCommand : public QUndoCommand {
 public:
  DocumentCommand(MainWindow* w, const QString& text) : QUndoCommand(text), w_(w) {}
  void undo() override;
  void redo() override;

 private:
  MainWindow* w_;
  bool first_ = true;  // pushed after the document applied the edit
};

// A change of the bubbles (placed, moved, resized, deleted): not an edit of the document (the
// bubbles are settings), but undoable like one. Undo also brings back the snake the change
// restarted, when it is still parked here (only the newest change keeps one: each holds a ROI's
// level set). A drag or a wheel on one bubble is one command. Suggested bubbles may have added
// lines to the label table: their undo takes those out, their redo puts them back.
class BubbleCommand : public QUndoCommand {
 public:
  BubbleCommand(MainWindow* w, std::vector<segmentation::Bubble> before, int selectedBefore,
                std::vector<segmentation::Bubble> after, int selectedAfter, std::shared_ptr<ParkedSnake> snake, int gesture,
                std::vector<segmentation::Label> labelsAdded);
  void undo() override;
  void redo() override;
  int id() const override { return 1; }
  bool mergeWith(const QUndoCommand* other) override;

 private:
  bool sameCount() const { return before_.size() == after_.size(); }
  MainWindow* w_;
  std::vector<segmentation::Bubble> before_, after_;
  int selectedBefore_, selectedAfter_;
  std::shared_ptr<ParkedSnake> snake_;
  std::vector<segmentation::Label> labelsAdded_;
  int gesture_;  // changes of one press-drag (or of the panel between presses) merge
  bool first_ = true;
};

}  // namespace osteo::app
