#include "EditCommands.h"

#include "MainWindow.h"

namespace osteo::app {

void DocumentCommand::undo() {
  if (!w_->mirroringHistory()) w_->undoEdit();
}

void DocumentCommand::redo() {
  if (first_) {
    first_ = false;
    return;
  }
  if (!w_->mirroringHistory()) w_->redoEdit();
}

}  // namespace osteo::app
