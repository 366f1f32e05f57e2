#include "NavigateTool.h"

#include <QCoreApplication>

#include "BrushTool.h"
#include "BubbleTool.h"
#include "PolygonTool.h"

namespace osteo::app {

QString NavigateTool::name() const { return QCoreApplication::translate("NavigateTool", "Navigate"); }
QString NavigateTool::tip() const { return QCoreApplication::translate("NavigateTool", "Click moves the crosshair (N)"); }
QString NavigateTool::hint() const {
  return QCoreApplication::translate("NavigateTool", "Navigate: click or drag to move the crosshair");
}

std::vector<std::unique_ptr<LabelTool>> labelTools(MainWindow& w) {
  std::vector<std::unique_ptr<LabelTool>> tools;
  tools.push_back(std::make_unique<NavigateTool>());
  tools.push_back(std::make_unique<BrushTool>(w));
  tools.push_back(std::make_unique<PolygonTool>(w));
  tools.push_back(std::make_unique<BubbleTool>(w));
  return tools;
}

}  // namespace osteo::app
