#include "ParamForm.h"

#include <QLabel>
#include <cstring>

namespace osteo::app {

ParamForm::ParamForm(QWidget* parent) : QWidget(parent), layout_(new QFormLayout(this)) {
  layout_->setContentsMargins(0, 0, 0, 0);
}

void ParamForm::clear() {
  while (layout_->rowCount() > 0) layout_->removeRow(0);
  object_.reset();
}

QString ParamForm::label(const char* name) {
  // Unit suffixes of the declarations read as units: young_mpa -> "Young (MPa)", size_mm -> "Size (mm)", bone_hu -> "Bone (HU)".
  QString s = QString::fromUtf8(name);
  static const std::pair<const char*, const char*> kUnits[] = {{"_mpa", " (MPa)"}, {"_mm", " (mm)"}, {"_hu", " (HU)"}, {"_n", " (N)"}};
  for (const auto& [suffix, unit] : kUnits)
    if (s.endsWith(suffix)) s = s.left(s.size() - int(std::strlen(suffix))) + unit;
  s.replace('_', ' ');
  if (!s.isEmpty()) s[0] = s[0].toUpper();
  return s;
}

void ParamForm::addRow(const char* name, QWidget* editor, const QString& tip) {
  editor->setObjectName(QString::fromUtf8(name));
  editor->setToolTip(tip);
  auto* l = new QLabel(label(name));
  l->setToolTip(tip);
  layout_->addRow(l, editor);
}

QWidget* ParamForm::field(const QString& name) const { return findChild<QWidget*>(name); }

}  // namespace osteo::app
