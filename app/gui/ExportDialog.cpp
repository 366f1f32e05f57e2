#include "ExportDialog.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <QVBoxLayout>

#include "ParamForm.h"

namespace osteo::app {

ExportDialog::ExportDialog(const pipeline::ExportParams& p, QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Export meshes"));
  auto* layout = new QVBoxLayout(this);
  auto* where = new QFormLayout;
  folder_ = new QLineEdit(QString::fromStdString(p.directory));
  folder_->setObjectName("export-folder");
  folder_->setToolTip(tr("The folder the files are written to (created if missing)"));
  auto* browse = new QPushButton(tr("Browse..."));
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, tr("Export folder"), folder_->text());
    if (!d.isEmpty()) folder_->setText(d);
  });
  auto* folderRow = new QHBoxLayout;
  folderRow->addWidget(folder_, 1);
  folderRow->addWidget(browse);
  where->addRow(tr("Folder"), folderRow);
  name_ = new QLineEdit(QString::fromStdString(p.name));
  name_->setObjectName("export-name");
  name_->setToolTip(tr("Base name: NAME.inp, NAME.msh, ..."));
  where->addRow(tr("Name"), name_);
  layout->addLayout(where);

  auto* formatBox = new QGroupBox(tr("Formats"));
  auto* grid = new QGridLayout(formatBox);
  for (size_t i = 0; i < exporter::kExportFormats.size(); ++i) {
    const auto& f = exporter::kExportFormats[i];
    auto* box = new QCheckBox(tr(f.title));
    box->setObjectName(QString("format-") + f.id);
    box->setChecked(std::find(p.formats.begin(), p.formats.end(), f.id) != p.formats.end());
    grid->addWidget(box, int(i / 2), int(i % 2));
    formats_.push_back(box);
  }
  layout->addWidget(formatBox);
  auto* materialBox = new QGroupBox(tr("Materials (.inp, .vtu)"));
  auto* ml = new QVBoxLayout(materialBox);
  materials_ = new ParamForm;
  materials_->edit(p.materials);
  ml->addWidget(materials_);
  layout->addWidget(materialBox);
  auto* loadBox = new QGroupBox(tr("Static step (.inp): fixed and loaded planes, force"));
  auto* ll = new QVBoxLayout(loadBox);
  load_ = new ParamForm;
  load_->edit(p.load);
  ll->addWidget(load_);
  layout->addWidget(loadBox);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  buttons->button(QDialogButtonBox::Ok)->setText(tr("Export"));
  buttons->button(QDialogButtonBox::Ok)->setObjectName("export-ok");
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  layout->addWidget(buttons);
}

QCheckBox* ExportDialog::formatBox(const QString& format) const { return findChild<QCheckBox*>("format-" + format); }

pipeline::ExportParams ExportDialog::params() const {
  pipeline::ExportParams p;
  p.directory = folder_->text().toStdString();
  p.name = name_->text().toStdString();
  p.formats.clear();
  for (size_t i = 0; i < formats_.size(); ++i)
    if (formats_[i]->isChecked()) p.formats.push_back(exporter::kExportFormats[i].id);
  p.materials = materials_->value<exporter::MaterialParams>();
  p.load = load_->value<exporter::LoadParams>();
  return p;
}

}  // namespace osteo::app
