cmake_minimum_required(VERSION 3.25)
project(OsteoMesh VERSION 0.1.0 LANGUAGES C CXX)  # C: VTK's MPI target and ITK's HDF5 probe need it

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  # Debug builds run the level set ~9x slower; tests and the workstation build optimised.
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG")

find_program(CCACHE ccache)
if(CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE})
endif()

# Real CT scans live beside the repository (CI has them, a fresh clone does not).
set(OSTEO_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Folder of real CT scans for realdata tests")

find_package(ITK 5.2 REQUIRED COMPONENTS ITKCommon ITKIOImageBase ITKIONIFTI ITKIONRRD ITKIOMeta
             ITKIOGDCM ITKLevelSets ITKImageFunction)
include(${ITK_USE_FILE})
find_package(GDCM REQUIRED)
# VTK, found once for the whole tree (a second find_package in a subfolder misses VTK's X11/GLEW
# dependencies): non-rendering modules for core, rendering ones for widgets. Never
# GUISupportQt/RenderingQt: Debian builds them with Qt5.
set(OSTEO_VTK_CORE VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore VTK::FiltersGeneral)
set(OSTEO_VTK_RENDERING VTK::RenderingCore VTK::RenderingOpenGL2 VTK::InteractionStyle VTK::FiltersSources)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonExecutionModel FiltersCore FiltersGeneral
             RenderingCore RenderingOpenGL2 InteractionStyle FiltersSources)
find_package(OpenMesh REQUIRED CONFIG)
# TetGen (libtet1.5-dev) has no CMake config.
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY tet REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # oblique NIfTI files ITK refuses (core/io/ObliqueNifti.h)
find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets OpenGL OpenGLWidgets Concurrent Test)

# The core tests under AddressSanitizer and UBSan: packaging/sanitize.sh builds build-asan with it.
option(OSTEO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(OSTEO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

enable_testing()
add_subdirectory(core)
add_subdirectory(widgets)
add_subdirectory(app)
add_subdirectory(tests)
add_subdirectory(packaging)
