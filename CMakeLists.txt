cmake_minimum_required(VERSION 3.25)

project(brume VERSION 0.1.0 LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Tests, examples and the code generator default to ON only when brume is the top-level
# project, so that add_subdirectory(brume) from another project builds just the library.
option(BRUME_BUILD_TESTS "Build the unit tests" ${PROJECT_IS_TOP_LEVEL})
option(BRUME_BUILD_EXAMPLES "Build the examples (brume-demo)" ${PROJECT_IS_TOP_LEVEL})
option(BRUME_BUILD_CODEGEN "Build the shader code generator (codegen/)" ${PROJECT_IS_TOP_LEVEL})
option(BRUME_BUILD_RUNTIME "Build the GPU runtime (runtime/: Vulkan compute, EGL + GLES)" ${PROJECT_IS_TOP_LEVEL})
option(BRUME_BUILD_SCENE "Build the scene file loader (scene/: JSON, raw and NRRD grids)" ${PROJECT_IS_TOP_LEVEL})
# The benchmark programs (not their tests): off in the sanitizer preset, where timings mean
# nothing, to keep that CI pass lean.
option(BRUME_BUILD_BENCHMARK_PROGRAMS "Build brume-bench-march and brume-bench-scenes" ${PROJECT_IS_TOP_LEVEL})
set(BRUME_SANITIZE "" CACHE STRING
    "Comma-separated -fsanitize= list for every target built here, e.g. address,undefined")

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_CONFIGURATION_TYPES AND NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# ---------------------------------------------------------------------------------------------
# Dependencies
# ---------------------------------------------------------------------------------------------
find_package(glm CONFIG REQUIRED)
# Debian's glm 0.9.9.8 defines glm::glm; some other glm packages define a plain `glm`.
if(TARGET glm::glm)
    set(BRUME_GLM_TARGET glm::glm)
elseif(TARGET glm)
    set(BRUME_GLM_TARGET glm)
else()
    message(FATAL_ERROR "find_package(glm) succeeded but defined neither glm::glm nor glm")
endif()

# ---------------------------------------------------------------------------------------------
# The library: header-only
# ---------------------------------------------------------------------------------------------
add_library(brume INTERFACE)
add_library(brume::brume ALIAS brume)
target_include_directories(brume INTERFACE
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(brume INTERFACE cxx_std_20)
target_link_libraries(brume INTERFACE ${BRUME_GLM_TARGET})

# ---------------------------------------------------------------------------------------------
# Project-wide settings for our own executables (never part of the installed target)
# ---------------------------------------------------------------------------------------------
add_library(brume_warnings INTERFACE)
target_compile_options(brume_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)
# GCC 12 reports false -Wrestrict errors inside libstdc++ for ordinary code such as
# `"\"" + s + "\""` once std::string::replace is inlined at -O2 (GCC bug 105329; seen with
# Debian's g++ 12.2).
target_compile_options(brume_warnings INTERFACE
    $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)

if(BRUME_SANITIZE)
    message(STATUS "brume: building with -fsanitize=${BRUME_SANITIZE}")
    add_compile_options(-fsanitize=${BRUME_SANITIZE} -fno-omit-frame-pointer
                        -fno-sanitize-recover=all)
    add_link_options(-fsanitize=${BRUME_SANITIZE})
endif()

# ---------------------------------------------------------------------------------------------
# Modules, bottom layer first. Each links only what is below it (checked at the end):
#   include/ (brume::brume)   kernels; nothing of ours
#   io/                       writing output files; nothing of ours
#   runtime/                  Vulkan compute, EGL + GLES; nothing of ours
#   codegen/                  trace, IR, emit, SPIR-V; include/
#   conformance/, render/     include/, codegen/, runtime/, io/
#   scene/                    scene files (JSON, grids); include/, io/
#   tools/                    the commands (brume, brume-scenes, brume-gpu-info); everything
# ---------------------------------------------------------------------------------------------
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
# The installed package: brumeConfig.cmake and the export sets of the modules that install.
set(BRUME_INSTALL_CMAKEDIR ${CMAKE_INSTALL_DATADIR}/cmake/brume
    CACHE STRING "Where brumeConfig.cmake is installed, relative to the prefix")
if(BRUME_BUILD_TESTS)
    enable_testing()
    include(BrumeTesting)
endif()

if(BRUME_BUILD_CODEGEN OR BRUME_BUILD_RUNTIME)
    add_subdirectory(io)
endif()

if(BRUME_BUILD_CODEGEN AND EXISTS ${PROJECT_SOURCE_DIR}/codegen/CMakeLists.txt)
    add_subdirectory(codegen)
endif()

if(BRUME_BUILD_RUNTIME AND EXISTS ${PROJECT_SOURCE_DIR}/runtime/CMakeLists.txt)
    add_subdirectory(runtime)
endif()

# Kernel conformance (`brume check`): needs the code generator and the GPU runtime.
if(BRUME_BUILD_CODEGEN AND BRUME_BUILD_RUNTIME AND EXISTS ${PROJECT_SOURCE_DIR}/conformance/CMakeLists.txt)
    add_subdirectory(conformance)
endif()

if(BRUME_BUILD_CODEGEN AND BRUME_BUILD_RUNTIME AND EXISTS ${PROJECT_SOURCE_DIR}/render/CMakeLists.txt)
    add_subdirectory(render)  # the cloud rendered natively, on Vulkan and on GLES (docs/render.md)
endif()

if(BRUME_BUILD_SCENE AND EXISTS ${PROJECT_SOURCE_DIR}/scene/CMakeLists.txt)
    add_subdirectory(scene)  # scene files: the JSON form of brume::scene (docs/scenes.md)
endif()

if(BRUME_BUILD_CODEGEN)
    add_subdirectory(tools)
endif()

if(BRUME_BUILD_EXAMPLES)
    add_subdirectory(examples)
endif()

# Benchmarks of the kernels against hand-written loops (benchmarks/): need the renderer's scene.
if(TARGET brume_render AND EXISTS ${PROJECT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
    add_subdirectory(benchmarks)
endif()

if(BRUME_BUILD_TESTS)
    add_subdirectory(tests)
endif()

include(BrumeLayers)
brume_check_layers()

# ---------------------------------------------------------------------------------------------
# Installation and package config: find_package(brume CONFIG [COMPONENTS codegen]):
# brume::brume, brume::codegen, brume::brume-cli and brume_add_shaders (docs/codegen.md)
# ---------------------------------------------------------------------------------------------

install(DIRECTORY include/brume DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS brume EXPORT brumeTargets)
install(EXPORT brumeTargets
    NAMESPACE brume::
    DESTINATION ${BRUME_INSTALL_CMAKEDIR})

configure_package_config_file(cmake/brumeConfig.cmake.in
    ${PROJECT_BINARY_DIR}/brumeConfig.cmake
    INSTALL_DESTINATION ${BRUME_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/brumeConfigVersion.cmake
    COMPATIBILITY SameMinorVersion
    ARCH_INDEPENDENT)
install(FILES
    ${PROJECT_BINARY_DIR}/brumeConfig.cmake
    ${PROJECT_BINARY_DIR}/brumeConfigVersion.cmake
    cmake/BrumeShaders.cmake
    cmake/brume_shader_driver.cpp
    DESTINATION ${BRUME_INSTALL_CMAKEDIR})
