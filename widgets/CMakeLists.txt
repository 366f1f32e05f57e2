# osteo_widgets: Qt6 widgets that show core data; they read it, never change the document.
add_library(osteo_widgets STATIC VtkRenderWidget.cpp SliceView.cpp VolumeView3D.cpp HistogramView.cpp MeshScene.cpp
            QualityHistogramView.cpp VtkRenderWidget.h SliceView.h VolumeView3D.h HistogramView.h MeshScene.h
            QualityHistogramView.h ViewState.cpp ViewState.h)
set_target_properties(osteo_widgets PROPERTIES AUTOMOC ON)
target_include_directories(osteo_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(osteo_widgets PUBLIC osteo_core Qt6::Widgets Qt6::OpenGLWidgets Qt6::OpenGL ${OSTEO_VTK_RENDERING})
vtk_module_autoinit(TARGETS osteo_widgets MODULES ${OSTEO_VTK_RENDERING})
