#include "PanelScroll.h"

#include <QScrollBar>
#include <QStyle>

namespace osteo::app {

QScrollArea* verticalScroller(QWidget* panel) {
  auto* scroll = new QScrollArea;
  scroll->setWidget(panel);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  const int bar = scroll->style()->pixelMetric(QStyle::PM_ScrollBarExtent);
  scroll->setMinimumWidth(panel->minimumSizeHint().width() + bar + 2 * scroll->frameWidth());
  return scroll;
}

}  // namespace osteo::app
