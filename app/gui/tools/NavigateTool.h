#pragma once
// Navigate: the views move the crosshair, pan and zoom themselves; the tool edits nothing.
#include "LabelTool.h"

namespace osteo::app {

class NavigateTool : public LabelTool {
 public:
  widgets::SliceTool id() const override { return widgets::SliceTool::Navigate; }
  const char* objectName() const override { return "tool-navigate"; }
  QString name() const override;
  QString key() const override { return "N"; }
  QString tip() const override;
  QString hint() const override;
};

}  // namespace osteo::app
