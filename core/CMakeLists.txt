# osteo_core: the pipeline as a library. ITK, GDCM, nlohmann-json; never Qt (checked below).
file(GLOB_RECURSE OSTEO_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(osteo_core STATIC ${OSTEO_CORE_SOURCES})
target_include_directories(osteo_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(osteo_core PUBLIC ${ITK_LIBRARIES} gdcmMSFF ${OSTEO_VTK_CORE} ${TETGEN_LIBRARY}
                      OpenMeshCore OpenMeshTools ZLIB::ZLIB nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(osteo_core SYSTEM PRIVATE ${TETGEN_INCLUDE_DIR})
target_compile_definitions(osteo_core PRIVATE TETLIBRARY)
vtk_module_autoinit(TARGETS osteo_core MODULES ${OSTEO_VTK_CORE})
target_compile_options(osteo_core PRIVATE -Wall -Wextra)
target_compile_definitions(osteo_core PUBLIC OSTEO_VERSION="${PROJECT_VERSION}"
  PRIVATE OSTEO_SOURCE_PRESETS="${PROJECT_SOURCE_DIR}/resources/presets")

# The core must not depend on Qt: fail the configure step if any of its link dependencies is Qt.
function(osteo_assert_no_qt target)
  get_target_property(libs ${target} LINK_LIBRARIES)
  foreach(lib IN LISTS libs)
    if(lib MATCHES "Qt[0-9]*::|Qt[0-9]*Core|libQt")
      message(FATAL_ERROR "${target} links ${lib}: core/ must not depend on Qt (see ARCHITECTURE.md)")
    endif()
  endforeach()
endfunction()
osteo_assert_no_qt(osteo_core)
