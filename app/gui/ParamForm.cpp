#include "ParamForm.h"

#include <QLabel>

namespace osteo::app {

ParamForm::ParamForm(QWidget* parent) : QWidget(parent), layout_(new QFormLayout(this)) {
  layout_->setContentsMargins(0, 0, 0, 0);
}

void ParamForm::clear() {
  while (layout_->rowCount() > 0) layout_->removeRow(0);
  object_.reset();
}

QString ParamForm::label(const char* name) {
  QString s = QString::fromUtf8(name).replace('_', ' ');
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
