# libFuzzer targets for the parsers of untrusted input, built on their own with Debian's clang
# (packaging/fuzz.sh) under AddressSanitizer and UndefinedBehaviorSanitizer. Each compiles only the
# core sources it exercises, so the fuzz build takes a minute, not the whole core's.
cmake_minimum_required(VERSION 3.20)
project(osteomesh_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(nlohmann_json REQUIRED)
find_package(ZLIB REQUIRED)
set(CORE ${CMAKE_CURRENT_SOURCE_DIR}/../../core)
add_compile_options(-g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
add_link_options(-fsanitize=fuzzer,address,undefined)
include_directories(${CORE})
link_libraries(nlohmann_json::nlohmann_json ZLIB::ZLIB)

add_executable(fuzz_dicom fuzz_dicom.cpp ${CORE}/io/DicomParser.cpp)
add_executable(fuzz_volume_header fuzz_volume_header.cpp ${CORE}/io/HeaderCheck.cpp ${CORE}/base/Numbers.cpp
               ${CORE}/base/Memory.cpp ${CORE}/base/Geometry.cpp)
add_executable(fuzz_journal fuzz_journal.cpp ${CORE}/document/Journal.cpp ${CORE}/document/Project.cpp
               ${CORE}/image/Crop.cpp ${CORE}/base/AtomicFile.cpp ${CORE}/base/Geometry.cpp)
add_executable(fuzz_numbers fuzz_numbers.cpp ${CORE}/base/Numbers.cpp)
add_executable(fuzz_recipe fuzz_recipe.cpp ${CORE}/pipeline/Recipe.cpp ${CORE}/export/ProvenanceReader.cpp ${CORE}/segmentation/LabelTable.cpp
               ${CORE}/segmentation/Forest.cpp
               ${CORE}/base/AtomicFile.cpp ${CORE}/base/Geometry.cpp)
add_executable(fuzz_manifest fuzz_manifest.cpp ${CORE}/pipeline/Manifest.cpp ${CORE}/base/Numbers.cpp)
