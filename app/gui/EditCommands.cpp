#include "EditCommands.h"

#include "MainWindow.h"
#include "SnakeRunner.h"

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

BubbleCommand::BubbleCommand(MainWindow* w, std::vector<segmentation::Bubble> before, int selectedBefore,
                             std::vector<segmentation::Bubble> after, int selectedAfter, std::shared_ptr<ParkedSnake> snake,
                             int gesture, std::vector<segmentation::Label> labelsAdded)
    : QUndoCommand(!labelsAdded.empty()           ? QObject::tr("Suggest bubbles")
                   : after.size() > before.size() ? QObject::tr("Place a bubble")
                   : after.size() < before.size() ? QObject::tr("Delete a bubble")
                                                  : QObject::tr("Move or resize a bubble")),
      w_(w), before_(std::move(before)), after_(std::move(after)), selectedBefore_(selectedBefore),
      selectedAfter_(selectedAfter), snake_(std::move(snake)), labelsAdded_(std::move(labelsAdded)), gesture_(gesture) {}

void BubbleCommand::undo() {
  w_->restoreBubbles(before_, selectedBefore_, snake_.get());
  if (!labelsAdded_.empty()) w_->setLabelLines(labelsAdded_, false);
}

void BubbleCommand::redo() {
  if (first_) {  // pushed once the window has the new bubbles
    first_ = false;
    return;
  }
  if (!labelsAdded_.empty()) w_->setLabelLines(labelsAdded_, true);
  w_->restoreBubbles(after_, selectedAfter_, nullptr);
}

bool BubbleCommand::mergeWith(const QUndoCommand* other) {
  const auto* o = static_cast<const BubbleCommand*>(other);
  if (o->gesture_ != gesture_ || !labelsAdded_.empty() || !o->labelsAdded_.empty() || !sameCount() || !o->sameCount() ||
      o->selectedBefore_ != selectedAfter_ || o->selectedAfter_ != selectedAfter_ || o->before_ != after_)
    return false;
  after_ = o->after_;
  return true;
}

}  // namespace osteo::app
