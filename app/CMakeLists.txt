add_executable(osteomesh-cli cli/main.cpp cli/Commands.cpp cli/CommandSupport.cpp cli/ReplayCommand.cpp cli/BatchCommand.cpp cli/Args.cpp)
target_link_libraries(osteomesh-cli PRIVATE osteo_core)

# The workstation: widgets + the main window (a library, so the GUI tests drive the same code).
add_library(osteo_gui STATIC gui/MainWindow.cpp gui/MainWindow.h gui/MainWindowSegmentation.cpp gui/MainWindowProject.cpp
            gui/MainWindowScan.cpp gui/MainWindowSettings.cpp gui/MainWindowTools.cpp gui/EditCommands.cpp gui/JobRunner.cpp gui/JobRunner.h gui/MainWindowReference.cpp
            gui/tools/LabelTool.h gui/tools/NavigateTool.cpp gui/tools/NavigateTool.h gui/tools/BrushTool.cpp
            gui/tools/BrushTool.h gui/tools/PolygonTool.cpp gui/tools/PolygonTool.h gui/tools/BubbleTool.cpp gui/tools/BubbleTool.h
            gui/EditCommands.h gui/FilterPanel.cpp gui/FilterPanel.h gui/LabelPanel.cpp gui/LabelPanel.h
            gui/ParamForm.cpp gui/ParamForm.h gui/SnakePanel.cpp gui/SnakePanel.h gui/SnakeRunner.cpp
            gui/SnakeRunner.h gui/ToolPanel.cpp gui/ToolPanel.h gui/MainWindowMesh.cpp gui/MeshPanel.cpp gui/MeshPanel.h
            gui/ExportDialog.cpp gui/ExportDialog.h gui/WelcomePage.cpp gui/WelcomePage.h gui/HelpDialogs.cpp
            gui/HelpDialogs.h gui/ClassifierPanel.cpp gui/ClassifierPanel.h gui/MainWindowClassifier.cpp
            gui/SpinBoxLetterKeys.cpp gui/SpinBoxLetterKeys.h gui/PanelScroll.cpp gui/PanelScroll.h gui/GuidePanel.cpp gui/GuidePanel.h
            ${PROJECT_SOURCE_DIR}/resources/osteomesh.qrc)
set_target_properties(osteo_gui PROPERTIES AUTOMOC ON AUTORCC ON)
target_include_directories(osteo_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/gui)
target_link_libraries(osteo_gui PUBLIC osteo_widgets Qt6::Concurrent)
add_executable(osteomesh gui/main.cpp)
target_link_libraries(osteomesh PRIVATE osteo_gui)

# The TetGen worker: only the sources it runs, so it does not load ITK and VTK at every start.
set(OSTEO_CORE_DIR ${PROJECT_SOURCE_DIR}/core)
add_executable(osteomesh-tetgen tetgen/main.cpp ${OSTEO_CORE_DIR}/volmesh/TetGenMesher.cpp ${OSTEO_CORE_DIR}/volmesh/TetMesh.cpp
               ${OSTEO_CORE_DIR}/surface/Surface.cpp)
target_include_directories(osteomesh-tetgen PRIVATE ${OSTEO_CORE_DIR})
target_include_directories(osteomesh-tetgen SYSTEM PRIVATE ${TETGEN_INCLUDE_DIR})
target_compile_definitions(osteomesh-tetgen PRIVATE TETLIBRARY)
target_link_libraries(osteomesh-tetgen PRIVATE ${TETGEN_LIBRARY} nlohmann_json::nlohmann_json Threads::Threads)
add_dependencies(osteomesh-cli osteomesh-tetgen)
