find_package(GTest REQUIRED)
include(GoogleTest)

# Core tests on phantoms and small arrays made in code.
add_executable(core_tests
  core/FiltersTest.cpp core/ImageFileTest.cpp core/DicomTest.cpp core/SliceCheckTest.cpp
  core/SegmentationTest.cpp core/RecipeTest.cpp core/PhantomTest.cpp core/CliTest.cpp
  core/SurfaceTest.cpp core/ThinShapesTest.cpp core/SelfIntersectionTest.cpp core/VolumeMeshTest.cpp core/ExportTest.cpp core/JournalTest.cpp core/LabelEditTest.cpp
  core/MalformedInputTest.cpp core/ReplayTest.cpp core/DocumentTest.cpp core/SolidifyTest.cpp core/LabelCompetitionTest.cpp
  core/JointSplitTest.cpp core/EdgeTrimTest.cpp core/LabelTopologyTest.cpp core/JointGapsTest.cpp core/CortexReachTest.cpp core/ClassifierTest.cpp core/BatchTest.cpp core/NarrowBandTest.cpp
  core/DicomFixtures.cpp core/TempDir.cpp)
target_link_libraries(core_tests PRIVATE osteo_core GTest::gtest_main)
target_compile_definitions(core_tests PRIVATE OSTEO_CLI="$<TARGET_FILE:osteomesh-cli>")
add_dependencies(core_tests osteomesh-cli)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core TIMEOUT 300)

# Tests on ../shared/data (CTest label realdata); they skip with a message when the folder is absent.
add_executable(realdata_tests core/RealDataTest.cpp core/RealMeshTest.cpp core/RealWholeBonesTest.cpp core/RealThickSlicesTest.cpp
  core/ClicksInParts.cpp core/DicomFixtures.cpp
  core/TempDir.cpp)
target_link_libraries(realdata_tests PRIVATE osteo_core GTest::gtest_main)
target_compile_definitions(realdata_tests PRIVATE OSTEO_DATA="${OSTEO_SHARED_DATA}" OSTEO_CLI="$<TARGET_FILE:osteomesh-cli>"
                           OSTEO_PRESETS="${PROJECT_SOURCE_DIR}/resources/presets")
add_dependencies(realdata_tests osteomesh-cli)
gtest_discover_tests(realdata_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS realdata TIMEOUT 600)

# The core must not include Qt headers either (the link check is in core/CMakeLists.txt).
add_test(NAME core_has_no_qt COMMAND sh -c "! grep -rlE '#include *<Q|#include *\"Q' '${PROJECT_SOURCE_DIR}/core'")
set_tests_properties(core_has_no_qt PROPERTIES LABELS core)
add_test(NAME core_layers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/core_layers.sh ${PROJECT_SOURCE_DIR}/core)
set_tests_properties(core_layers PROPERTIES LABELS core)

add_subdirectory(bench)

# The parsers of untrusted input under libFuzzer, ASan and UBSan (a build of their own with clang).
add_test(NAME fuzz_parsers COMMAND ${PROJECT_SOURCE_DIR}/packaging/fuzz.sh)
set_tests_properties(fuzz_parsers PROPERTIES LABELS fuzz TIMEOUT 900)

# A cohort as a SLURM job array on a single-node SLURM the test starts and stops (skipped, saying
# why, where SLURM is not installed or slurmd cannot run).
add_test(NAME slurm_cohort COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_cohort.sh $<TARGET_FILE:osteomesh-cli>)
set_tests_properties(slurm_cohort PROPERTIES LABELS slurm TIMEOUT 900 SKIP_RETURN_CODE 77)

# GUI tests: QtTest under Xvfb (QOpenGLWidget needs the xcb platform, not offscreen).
add_executable(workstation_tests app/WorkstationTest.cpp core/DicomFixtures.cpp core/TempDir.cpp)
set_target_properties(workstation_tests PROPERTIES AUTOMOC ON)
target_link_libraries(workstation_tests PRIVATE osteo_gui Qt6::Test)
target_compile_definitions(workstation_tests PRIVATE OSTEO_DATA="${OSTEO_SHARED_DATA}" OSTEO_CLI="$<TARGET_FILE:osteomesh-cli>"
                           OSTEO_SCREENSHOTS="${CMAKE_BINARY_DIR}/screenshots")
set(OSTEO_XVFB xvfb-run -a -s "-screen 0 1600x1200x24")
add_test(NAME workstation COMMAND ${OSTEO_XVFB} $<TARGET_FILE:workstation_tests> clickInOneViewMovesTheOthers
         wheelAndKeysScrollSlices rightDragChangesWindowLevelAndPixels drawRoiThenCropUndoRedo histogramCoversTheVolume
         folderWithTwoSeriesAsksWhichToOpen dropAFileToOpenIt droppingAMalformedFileKeepsTheDocument seriesWithAGapIsRefusedAndKeepsTheDocument saveAndReopenGivesTheSameDocument killedSessionIsRecovered
         bridgeSurvivesDockResizeHideShowAndTwoInstances intensityRegionOverlayFollowsTheThresholds
         choosingAPresetLoadsItsParameters welcomePageOffersThePhantomAndRecentProjects helpShowsShortcutsAndAbout
         everyParameterHasATooltip jobsRunInOrderAndOneCancelDropsThemAll
         layoutsAndScreenshots)
set_tests_properties(workstation PROPERTIES LABELS gui ENVIRONMENT "QT_QPA_PLATFORM=xcb" TIMEOUT 300)
# High-DPI: the same interactions at a device pixel ratio of 2.
add_test(NAME workstation_hidpi COMMAND ${OSTEO_XVFB} $<TARGET_FILE:workstation_tests> clickInOneViewMovesTheOthers
         rightDragChangesWindowLevelAndPixels bridgeSurvivesDockResizeHideShowAndTwoInstances)
set_tests_properties(workstation_hidpi PROPERTIES LABELS gui ENVIRONMENT "QT_QPA_PLATFORM=xcb;QT_SCALE_FACTOR=2" TIMEOUT 300)
add_test(NAME workstation_vhf_knee COMMAND ${OSTEO_XVFB} $<TARGET_FILE:workstation_tests> opensVhfKneeWithTheDefectWarning
         loadingNeverStallsTheEventLoop cancelStopsLoadingWithinASecond)
# It measures event-loop gaps and cancel latency: alone, not beside another test taking the cores.
set_tests_properties(workstation_vhf_knee PROPERTIES LABELS "gui;realdata" ENVIRONMENT "QT_QPA_PLATFORM=xcb" TIMEOUT 300 RUN_SERIAL ON
                     SKIP_REGULAR_EXPRESSION "SKIP")

add_executable(segmentation_gui_tests app/SegmentationGuiTest.cpp core/TempDir.cpp)
set_target_properties(segmentation_gui_tests PROPERTIES AUTOMOC ON)
target_link_libraries(segmentation_gui_tests PRIVATE osteo_gui Qt6::Test)
target_compile_definitions(segmentation_gui_tests PRIVATE OSTEO_SCREENSHOTS="${CMAKE_BINARY_DIR}/screenshots"
                           OSTEO_CLI="$<TARGET_FILE:osteomesh-cli>" OSTEO_DATA="${OSTEO_SHARED_DATA}")
add_test(NAME segmentation_gui COMMAND ${OSTEO_XVFB} $<TARGET_FILE:segmentation_gui_tests>)
set_tests_properties(segmentation_gui PROPERTIES LABELS gui ENVIRONMENT "QT_QPA_PLATFORM=xcb" TIMEOUT 300)
add_test(NAME segmentation_gui_vhf_knee COMMAND ${OSTEO_XVFB} $<TARGET_FILE:segmentation_gui_tests> snakeOnTheVhfKneeTibia)
set_tests_properties(segmentation_gui_vhf_knee PROPERTIES LABELS "gui;realdata" TIMEOUT 300 SKIP_REGULAR_EXPRESSION "SKIP"
                     ENVIRONMENT "QT_QPA_PLATFORM=xcb;OSTEO_REALDATA=1")

add_executable(neck_gui_tests app/NeckGuiTest.cpp core/ClicksInParts.cpp core/TempDir.cpp)
set_target_properties(neck_gui_tests PROPERTIES AUTOMOC ON)
target_link_libraries(neck_gui_tests PRIVATE osteo_gui Qt6::Test)
target_compile_definitions(neck_gui_tests PRIVATE OSTEO_SCREENSHOTS="${CMAKE_BINARY_DIR}/screenshots"
                           OSTEO_CLI="$<TARGET_FILE:osteomesh-cli>" OSTEO_DATA="${OSTEO_SHARED_DATA}")
add_test(NAME neck_gui COMMAND ${OSTEO_XVFB} $<TARGET_FILE:neck_gui_tests>)
set_tests_properties(neck_gui PROPERTIES LABELS "gui;realdata" TIMEOUT 600 SKIP_REGULAR_EXPRESSION "SKIP"
                     ENVIRONMENT "QT_QPA_PLATFORM=xcb")

add_executable(usability_gui_tests app/UsabilityGuiTest.cpp core/TempDir.cpp)
set_target_properties(usability_gui_tests PROPERTIES AUTOMOC ON)
target_link_libraries(usability_gui_tests PRIVATE osteo_gui Qt6::Test)
target_compile_definitions(usability_gui_tests PRIVATE OSTEO_SCREENSHOTS="${CMAKE_BINARY_DIR}/screenshots"
                           OSTEO_CLI="$<TARGET_FILE:osteomesh-cli>")
add_test(NAME usability_gui COMMAND ${OSTEO_XVFB} $<TARGET_FILE:usability_gui_tests>)
set_tests_properties(usability_gui PROPERTIES LABELS gui ENVIRONMENT "QT_QPA_PLATFORM=xcb" TIMEOUT 300)

add_executable(mesh_gui_tests app/MeshGuiTest.cpp core/TempDir.cpp)
set_target_properties(mesh_gui_tests PROPERTIES AUTOMOC ON)
target_link_libraries(mesh_gui_tests PRIVATE osteo_gui Qt6::Test)
target_compile_definitions(mesh_gui_tests PRIVATE OSTEO_SCREENSHOTS="${CMAKE_BINARY_DIR}/screenshots"
                           OSTEO_CLI="$<TARGET_FILE:osteomesh-cli>" OSTEO_DATA="${OSTEO_SHARED_DATA}")
add_dependencies(mesh_gui_tests osteomesh-cli)
add_test(NAME mesh_gui COMMAND ${OSTEO_XVFB} $<TARGET_FILE:mesh_gui_tests>)
set_tests_properties(mesh_gui PROPERTIES LABELS gui ENVIRONMENT "QT_QPA_PLATFORM=xcb" TIMEOUT 600)
add_test(NAME mesh_gui_vhf_knee COMMAND ${OSTEO_XVFB} $<TARGET_FILE:mesh_gui_tests> vhfKneeFromScanToSolvedDeck)
# Alone: beside the multi-threaded realdata runs (several bones, every core) its snake step took 145 s
# of a 120 s wait; alone the whole test takes about 190 s.
set_tests_properties(mesh_gui_vhf_knee PROPERTIES LABELS "gui;realdata" TIMEOUT 600 SKIP_REGULAR_EXPRESSION "SKIP"
                     ENVIRONMENT "QT_QPA_PLATFORM=xcb;OSTEO_REALDATA=1" RUN_SERIAL ON)

# The user guide and the README show only screenshots that are in the repository.
# The README and the man page list the export formats the program has (its usage prints the table).
add_test(NAME docs_list_every_export_format COMMAND sh -c "f=$($<TARGET_FILE:osteomesh-cli> --help | grep -o -- '--formats [a-z0-9_,]*' | head -1 | cut -d' ' -f2) && test -n \"$f\" && grep -q -- \"$f\" '${PROJECT_SOURCE_DIR}/README.md' && grep -q -- \"$f\" '${PROJECT_SOURCE_DIR}/packaging/osteomesh-cli.1' && echo \"$f in both\"")
set_tests_properties(docs_list_every_export_format PROPERTIES LABELS docs)
add_test(NAME docs_list_every_stage_parameter COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs_stages.sh $<TARGET_FILE:osteomesh-cli>
         ${PROJECT_SOURCE_DIR}/packaging/osteomesh-cli.1)
set_tests_properties(docs_list_every_stage_parameter PROPERTIES LABELS docs)
add_test(NAME docs_images_exist COMMAND sh -c "cd '${PROJECT_SOURCE_DIR}' && n=0 && for i in $(grep -ohE 'images/[a-z0-9-]+[.]png' README.md docs/user-guide.md); do test -f docs/$i || { echo missing docs/$i; exit 1; }; n=$((n+1)); done && echo $n images present && test $n -gt 10")
set_tests_properties(docs_images_exist PROPERTIES LABELS docs)
