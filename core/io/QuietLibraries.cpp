#include "io/QuietLibraries.h"

#include <gdcmTrace.h>
#include <itkObject.h>
#include <vtkObject.h>

namespace osteo::io {

void quietLibraries() {
  gdcm::Trace::SetError(false);
  gdcm::Trace::SetWarning(false);
  gdcm::Trace::SetDebug(false);
  itk::Object::GlobalWarningDisplayOff();
  vtkObject::GlobalWarningDisplayOff();
}

}  // namespace osteo::io
