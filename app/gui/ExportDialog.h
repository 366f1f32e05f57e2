#pragma once
// The export dialog: the folder and base name, every format of the core (the .inp deck for
// Abaqus/CalculiX, Gmsh .msh 4.1 and 2.2, VTU, binary and ASCII STL, PLY, OBJ), and the deck's
// options: homogeneous or HU-mapped (Bonemat-style) materials with the scan's calibration, the fixed
// and loaded planes, the force and C3D10 elements. Provenance goes into every text file.
#include <QDialog>

#include "pipeline/MeshStages.h"

class QLineEdit;
class QCheckBox;

namespace osteo::app {

class ParamForm;

class ExportDialog : public QDialog {
  Q_OBJECT
 public:
  explicit ExportDialog(const pipeline::ExportParams& initial, QWidget* parent = nullptr);
  pipeline::ExportParams params() const;
  QLineEdit* folderEdit() const { return folder_; }
  QCheckBox* formatBox(const QString& format) const;
  ParamForm* materialsForm() const { return materials_; }
  ParamForm* loadForm() const { return load_; }

 private:
  QLineEdit* folder_ = nullptr;
  QLineEdit* name_ = nullptr;
  std::vector<QCheckBox*> formats_;
  ParamForm* materials_ = nullptr;
  ParamForm* load_ = nullptr;
};

}  // namespace osteo::app
