# Benchmarks: programs that print figures; run by hand, never asserted.
add_executable(segment_bench segment_bench.cpp)
target_link_libraries(segment_bench PRIVATE osteo_core)
target_compile_definitions(segment_bench PRIVATE OSTEO_DATA="${OSTEO_SHARED_DATA}" OSTEO_CLI="$<TARGET_FILE:osteomesh-cli>")

add_executable(mesh_bench mesh_bench.cpp)
target_link_libraries(mesh_bench PRIVATE osteo_core)
target_compile_definitions(mesh_bench PRIVATE OSTEO_DATA="${OSTEO_SHARED_DATA}" OSTEO_CLI="$<TARGET_FILE:osteomesh-cli>"
                           OSTEO_PEERS="${PROJECT_SOURCE_DIR}/../shared/peers")

add_executable(gui_bench gui_bench.cpp)
target_link_libraries(gui_bench PRIVATE osteo_gui)
target_compile_definitions(gui_bench PRIVATE OSTEO_DATA="${OSTEO_SHARED_DATA}")

add_executable(segmentation_bench segmentation_bench.cpp)
target_link_libraries(segmentation_bench PRIVATE osteo_gui)
target_compile_definitions(segmentation_bench PRIVATE OSTEO_DATA="${OSTEO_SHARED_DATA}")

add_executable(mesh_gui_bench mesh_gui_bench.cpp)
target_link_libraries(mesh_gui_bench PRIVATE osteo_gui)
target_compile_definitions(mesh_gui_bench PRIVATE OSTEO_CLI="$<TARGET_FILE:osteomesh-cli>")

add_executable(first_session_bench first_session_bench.cpp)
target_link_libraries(first_session_bench PRIVATE osteo_gui Qt6::Test)
target_compile_definitions(first_session_bench PRIVATE OSTEO_DATA="${OSTEO_SHARED_DATA}" OSTEO_CLI="$<TARGET_FILE:osteomesh-cli>")

add_executable(neck_clicks_bench neck_clicks_bench.cpp ../core/ClicksInParts.cpp ../core/TempDir.cpp)
target_link_libraries(neck_clicks_bench PRIVATE osteo_core)
target_compile_definitions(neck_clicks_bench PRIVATE OSTEO_DATA="${OSTEO_SHARED_DATA}" OSTEO_CLI="$<TARGET_FILE:osteomesh-cli>")
