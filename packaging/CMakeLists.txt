# Installation layout (FHS) and the Debian package: `packaging/deb.sh` builds it with CPack.
include(GNUInstallDirs)
install(TARGETS osteomesh osteomesh-cli osteomesh-tetgen RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The presets sit at BINDIR/../share/osteomesh/presets, where pipeline::presetDirectory() looks.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/presets DESTINATION ${CMAKE_INSTALL_DATADIR}/osteomesh)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/osteomesh.svg DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
install(FILES osteomesh.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES osteomesh-mime.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages RENAME osteomesh.xml)
# Debian wants man pages compressed.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/osteomesh-cli.1.gz
                   COMMAND gzip -9n -c ${CMAKE_CURRENT_SOURCE_DIR}/osteomesh-cli.1 > ${CMAKE_CURRENT_BINARY_DIR}/osteomesh-cli.1.gz
                   DEPENDS osteomesh-cli.1)
add_custom_target(manpage ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/osteomesh-cli.1.gz)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/osteomesh-cli.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME osteomesh)
set(CPACK_PACKAGE_VENDOR "OsteoMesh")
set(CPACK_PACKAGE_CONTACT "OsteoMesh developers <dev@osteomesh.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "CT scan to finite-element-ready bone meshes")
set(CPACK_PACKAGE_DESCRIPTION "OsteoMesh loads a CT scan of a limb, enhances it, segments each bone with a region-competition snake and manual correction, makes watertight surfaces and TetGen tetrahedra, and exports an Abaqus/CalculiX deck, Gmsh, VTU, STL, PLY and OBJ files. It ships the workstation (osteomesh) and a headless command line (osteomesh-cli).")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_STRIP_FILES ON)
# The shared libraries' packages, exact, from dpkg-shlibdeps; plus what the GUI loads at run time
# without linking it: Mesa's drivers (software GL included), a font, Qt's SVG icon plugin.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libgl1-mesa-dri, fonts-dejavu-core, libqt6svg6")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "calculix-ccx")
include(CPack)

add_test(NAME deb_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/deb-test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(deb_package PROPERTIES LABELS package TIMEOUT 600)
