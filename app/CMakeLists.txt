add_executable(osteomesh-cli cli/main.cpp cli/Commands.cpp cli/Args.cpp)
target_link_libraries(osteomesh-cli PRIVATE osteo_core)
