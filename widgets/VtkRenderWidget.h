#pragma once
// The Qt6 <-> VTK bridge: a QOpenGLWidget driving a vtkGenericOpenGLRenderWindow (Debian's VTK Qt
// module is built against Qt5). VTK renders into its own framebuffer inside Qt's context; paintGL
// blits it into the widget's framebuffer. Mouse, wheel and key events go to a
// vtkGenericRenderWindowInteractor. See ../shared/ARCHITECTURE.md for why each step is needed.
#include <QOpenGLWidget>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

class vtkGenericOpenGLRenderWindow;
class vtkGenericRenderWindowInteractor;
class vtkRenderer;
class vtkObject;

namespace osteo::widgets {

class VtkRenderWidget : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit VtkRenderWidget(QWidget* parent = nullptr);
  ~VtkRenderWidget() override;

  vtkRenderer* renderer() const;
  vtkGenericOpenGLRenderWindow* renderWindow() const;
  vtkGenericRenderWindowInteractor* interactor() const;

  // Call once before QApplication: the format VTK needs (OpenGL 3.2 core, alpha, depth, no MSAA).
  static void setDefaultSurfaceFormat();

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;

 private:
  void cleanupGL();
  void forwardMouse(QMouseEvent* e, unsigned long event);
  static void onVtkEvent(vtkObject* caller, unsigned long event, void* client, void* callData);

  QMetaObject::Connection contextGone_;
  bool painting_ = false;  // inside paintGL: VTK's frame event then needs no new paint
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkGenericRenderWindowInteractor> interactor_;
  vtkSmartPointer<vtkRenderer> renderer_;
};

}  // namespace osteo::widgets
