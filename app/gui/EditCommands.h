#pragma once
// The undoable edits of the workstation (QUndoStack commands). Each is journalled by the window
// before it is pushed; undo and redo journal themselves, except while a saved state is replayed.
#include <QUndoCommand>
#include <memory>

#include "image/Volume.h"
#include "segmentation/LabelEdit.h"

namespace osteo::app {

class MainWindow;

// Crop and filter: both volumes (and label maps) are immutable snapshots or unchanged pointers, so
// undo and redo swap pointers.
class SwapCommand : public QUndoCommand {
 public:
  struct Snapshot {
    std::shared_ptr<const image::ScanVolume> volume;
    std::shared_ptr<image::LabelVolume> labels;
  };
  SwapCommand(MainWindow* w, const QString& text, Snapshot before, Snapshot after);
  void undo() override;
  void redo() override;

 private:
  MainWindow* w_;
  Snapshot before_, after_;
  bool first_ = true;
};

// A label-map change, already applied when pushed: undo reverts its runs, redo applies them.
class LabelCommand : public QUndoCommand {
 public:
  LabelCommand(MainWindow* w, const QString& text, segmentation::LabelDelta delta);
  void undo() override;
  void redo() override;
  const segmentation::LabelDelta& delta() const { return delta_; }

 private:
  MainWindow* w_;
  segmentation::LabelDelta delta_;
  bool first_ = true;
};

}  // namespace osteo::app
