# Fuzz targets (libFuzzer, under AddressSanitizer and UBSan): a project of its own, built with
# Debian's clang by scripts/fuzz (docs/security.md), from the same sources as brume's scene
# module and the tools' command-line helpers:
#   brume_fuzz_scene  the scene loader (JSON text plus a small grid file)
#   brume_fuzz_grid   the raw and NRRD readers
#   brume_fuzz_vdb    the OpenVDB reader
#   brume_fuzz_cli    the command-line parsing of tools/cli.hpp over CLI11
cmake_minimum_required(VERSION 3.25)
project(brume_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "brume fuzz targets need clang's libFuzzer (Debian: clang, libclang-rt-14-dev); "
                        "configure with -DCMAKE_CXX_COMPILER=clang++ (scripts/fuzz does)")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(brume_root ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_path(brume_openvdb_module FindOpenVDB.cmake
          PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB NO_DEFAULT_PATH REQUIRED)
list(APPEND CMAKE_MODULE_PATH ${brume_openvdb_module})
find_package(OpenVDB REQUIRED)

set(sanitize -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)

# The library is instrumented for coverage and the sanitizers, without libFuzzer's main.
add_library(brume_fuzz_scene_io STATIC
    ${brume_root}/scene/src/load.cpp ${brume_root}/scene/src/grid_file.cpp
    ${brume_root}/scene/src/vdb_file.cpp ${brume_root}/scene/src/input_limits.cpp)
target_include_directories(brume_fuzz_scene_io PUBLIC ${brume_root}/scene/include ${brume_root}/include)
target_compile_definitions(brume_fuzz_scene_io PRIVATE BRUME_HAVE_OPENVDB=1)
target_compile_options(brume_fuzz_scene_io PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)
target_link_libraries(brume_fuzz_scene_io PUBLIC glm::glm PRIVATE nlohmann_json::nlohmann_json OpenVDB::openvdb)

foreach(target scene grid vdb cli)
    add_executable(brume_fuzz_${target} fuzz_${target}.cpp)
    target_compile_options(brume_fuzz_${target} PRIVATE ${sanitize})
    target_link_options(brume_fuzz_${target} PRIVATE ${sanitize})
    target_include_directories(brume_fuzz_${target} PRIVATE ${brume_root}/tools)
    target_compile_definitions(brume_fuzz_${target} PRIVATE BRUME_FUZZ_SCENE_IO=1)
    if(target STREQUAL "cli")
        target_link_libraries(brume_fuzz_${target} PRIVATE CLI11::CLI11)
    else()
        target_link_libraries(brume_fuzz_${target} PRIVATE brume_fuzz_scene_io)
    endif()
endforeach()
