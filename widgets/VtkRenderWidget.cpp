#include "VtkRenderWidget.h"

#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QOpenGLExtraFunctions>
#include <QSurfaceFormat>
#include <QWheelEvent>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkOpenGLFramebufferObject.h>
#include <vtkRenderer.h>

namespace osteo::widgets {

void VtkRenderWidget::setDefaultSurfaceFormat() {
  QSurfaceFormat f;
  f.setRenderableType(QSurfaceFormat::OpenGL);
  f.setVersion(3, 2);
  f.setProfile(QSurfaceFormat::CoreProfile);
  f.setAlphaBufferSize(8);
  f.setDepthBufferSize(8);
  f.setSamples(0);
  QSurfaceFormat::setDefaultFormat(f);
}

VtkRenderWidget::VtkRenderWidget(QWidget* parent) : QOpenGLWidget(parent) {
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  window_->SetReadyForRendering(false);
  window_->SetFrameBlitModeToNoBlit();
  window_->SetMultiSamples(0);
  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  window_->AddRenderer(renderer_);
  interactor_ = vtkSmartPointer<vtkGenericRenderWindowInteractor>::New();
  interactor_->SetRenderWindow(window_);
  interactor_->SetInteractorStyle(vtkSmartPointer<vtkInteractorStyleTrackballCamera>::New());
  interactor_->EnableRenderOff();  // Qt decides when to paint
  auto cb = vtkSmartPointer<vtkCallbackCommand>::New();
  cb->SetClientData(this);
  cb->SetCallback(&VtkRenderWidget::onVtkEvent);
  for (unsigned long e : {vtkCommand::WindowMakeCurrentEvent, vtkCommand::WindowIsCurrentEvent,
                          vtkCommand::WindowFrameEvent})
    window_->AddObserver(e, cb);
  interactor_->AddObserver(vtkCommand::RenderEvent, cb);
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(160, 160);  // a layout (a floating dock) must not collapse the view to nothing
}

VtkRenderWidget::~VtkRenderWidget() {
  // QOpenGLWidget destroys the context after this destructor: its signal must not reach us then.
  disconnect(contextGone_);
  makeCurrent();
  cleanupGL();
  doneCurrent();
}

vtkRenderer* VtkRenderWidget::renderer() const { return renderer_; }
vtkGenericOpenGLRenderWindow* VtkRenderWidget::renderWindow() const { return window_; }
vtkGenericRenderWindowInteractor* VtkRenderWidget::interactor() const { return interactor_; }

void VtkRenderWidget::onVtkEvent(vtkObject*, unsigned long event, void* client, void* callData) {
  auto* self = static_cast<VtkRenderWidget*>(client);
  switch (event) {
    case vtkCommand::WindowMakeCurrentEvent:
      // Not QOpenGLWidget::makeCurrent(): that rebinds Qt's FBO behind VTK's state cache.
      if (QOpenGLContext* c = self->context()) c->makeCurrent(c->surface());
      break;
    case vtkCommand::WindowIsCurrentEvent:
      *static_cast<bool*>(callData) = QOpenGLContext::currentContext() == self->context();
      break;
    case vtkCommand::WindowFrameEvent:
    case vtkCommand::RenderEvent:
      // A frame VTK finished inside paintGL is blitted there; asking for another paint would
      // render again and again (a busy loop on software GL).
      if (!self->painting_) self->update();
      break;
  }
}

void VtkRenderWidget::initializeGL() {
  window_->SetOwnContext(0);
  window_->OpenGLInitContext();
  window_->SetReadyForRendering(true);
  window_->SetMapped(1);
  contextGone_ = connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, [this] { cleanupGL(); }, Qt::DirectConnection);
}

void VtkRenderWidget::cleanupGL() {
  if (window_->GetReadyForRendering()) {
    window_->Finalize();
    window_->SetReadyForRendering(false);
  }
}

void VtkRenderWidget::resizeGL(int w, int h) {
  const qreal dpr = devicePixelRatioF();
  interactor_->UpdateSize(int(w * dpr), int(h * dpr));
  window_->SetSize(int(w * dpr), int(h * dpr));
}

void VtkRenderWidget::paintGL() {
  if (!window_->GetReadyForRendering()) return;
  painting_ = true;
  window_->Render();
  painting_ = false;
  // Blit VTK's framebuffer into the widget's.
  auto* f = context()->extraFunctions();
  vtkOpenGLFramebufferObject* fbo = window_->GetRenderFramebuffer();
  if (!fbo) return;
  const int* size = fbo->GetLastSize();
  f->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  window_->BlitDisplayFramebuffer(0, 0, 0, size[0], size[1], 0, 0, size[0], size[1], GL_COLOR_BUFFER_BIT, GL_NEAREST);
  // VTK leaves alpha 0: make the widget opaque, or grabs come out transparent.
  f->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
  f->glClearColor(0, 0, 0, 1);
  f->glClear(GL_COLOR_BUFFER_BIT);
  f->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
}

void VtkRenderWidget::forwardMouse(QMouseEvent* e, unsigned long event) {
  const qreal dpr = devicePixelRatioF();
  const QPointF p = e->position();
  interactor_->SetEventInformationFlipY(int(p.x() * dpr), int(p.y() * dpr), (e->modifiers() & Qt::ControlModifier) != 0,
                                        (e->modifiers() & Qt::ShiftModifier) != 0);
  interactor_->InvokeEvent(event, e);
}

void VtkRenderWidget::mousePressEvent(QMouseEvent* e) {
  const unsigned long ev = e->button() == Qt::LeftButton    ? vtkCommand::LeftButtonPressEvent
                           : e->button() == Qt::RightButton ? vtkCommand::RightButtonPressEvent
                                                            : vtkCommand::MiddleButtonPressEvent;
  forwardMouse(e, ev);
}

void VtkRenderWidget::mouseReleaseEvent(QMouseEvent* e) {
  const unsigned long ev = e->button() == Qt::LeftButton    ? vtkCommand::LeftButtonReleaseEvent
                           : e->button() == Qt::RightButton ? vtkCommand::RightButtonReleaseEvent
                                                            : vtkCommand::MiddleButtonReleaseEvent;
  forwardMouse(e, ev);
}

void VtkRenderWidget::mouseMoveEvent(QMouseEvent* e) { forwardMouse(e, vtkCommand::MouseMoveEvent); }

void VtkRenderWidget::wheelEvent(QWheelEvent* e) {
  const qreal dpr = devicePixelRatioF();
  interactor_->SetEventInformationFlipY(int(e->position().x() * dpr), int(e->position().y() * dpr));
  interactor_->InvokeEvent(e->angleDelta().y() > 0 ? vtkCommand::MouseWheelForwardEvent : vtkCommand::MouseWheelBackwardEvent, e);
}

}  // namespace osteo::widgets
