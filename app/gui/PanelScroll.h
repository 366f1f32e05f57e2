#pragma once
// A left dock's panel in a scroll area that scrolls vertically only and is never narrower than the
// panel, so that a tall panel (Mesh, Labels and tools) scrolls instead of being cut off at the side
// (a focused field scrolled the Mesh panel sideways, hiding its labels).
#include <QScrollArea>

namespace osteo::app {

QScrollArea* verticalScroller(QWidget* panel);

}  // namespace osteo::app
