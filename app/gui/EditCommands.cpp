#include "EditCommands.h"

#include "MainWindow.h"

namespace osteo::app {

SwapCommand::SwapCommand(MainWindow* w, const QString& text, Snapshot before, Snapshot after)
    : QUndoCommand(text), w_(w), before_(std::move(before)), after_(std::move(after)) {}

void SwapCommand::undo() {
  if (!w_->replaying()) w_->journal({{"op", "undo"}});
  w_->showVolume(before_.volume, before_.labels);
}

void SwapCommand::redo() {
  if (!first_ && !w_->replaying()) w_->journal({{"op", "redo"}});
  first_ = false;
  w_->showVolume(after_.volume, after_.labels);
}

LabelCommand::LabelCommand(MainWindow* w, const QString& text, segmentation::LabelDelta delta)
    : QUndoCommand(text), w_(w), delta_(std::move(delta)) {}

void LabelCommand::undo() {
  if (!w_->replaying()) w_->journal({{"op", "undo"}});
  delta_.revert(*w_->labels());
  w_->labelsChanged(delta_);
}

void LabelCommand::redo() {
  if (first_) {  // applied by the tool that made it
    first_ = false;
    return;
  }
  if (!w_->replaying()) w_->journal({{"op", "redo"}});
  delta_.apply(*w_->labels());
  w_->labelsChanged(delta_);
}

}  // namespace osteo::app
