#include "surface/VtkTask.h"

#include <vtkAlgorithm.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkSmartPointer.h>

namespace osteo::surface {

namespace {
struct ProgressData {
  const TaskContext* ctx;
  const char* what;
};
}  // namespace

Status runVtk(vtkAlgorithm* filter, const TaskContext& ctx, const char* what) {
  ProgressData data{&ctx, what};
  auto cb = vtkSmartPointer<vtkCallbackCommand>::New();
  cb->SetClientData(&data);
  cb->SetCallback([](vtkObject* caller, unsigned long, void* client, void* call) {
    auto* d = static_cast<ProgressData*>(client);
    d->ctx->progress(*static_cast<double*>(call), d->what);
    if (d->ctx->cancelled()) static_cast<vtkAlgorithm*>(caller)->SetAbortExecute(1);
  });
  const unsigned long tag = filter->AddObserver(vtkCommand::ProgressEvent, cb);
  filter->Update();
  filter->RemoveObserver(tag);
  if (ctx.cancelled()) return cancelledError();
  return ok();
}

}  // namespace osteo::surface
