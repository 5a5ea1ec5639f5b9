# brume_conformance: every public kernel on one batch of inputs, natively (double reference,
# float), on Vulkan (SPIR-V compute) and on GLES (GLSL ES 3.00 fragment shaders), judged against
# the GPU precision rules. Added by the root CMakeLists.txt after codegen/ and runtime/.
#
# Targets:
#   brume_conformance        the library (adapters, batches, bounded type, backends, report)
#   brume_conformance_tests  tests/conformance/test_*.cpp (doctest), CTest prefix "conformance/"
# The command `brume check` (tools/) is built on it; tools/CMakeLists.txt also runs it under
# CTest: conformance/native, conformance/vulkan, conformance/gles, and the forced skip/failure
# paths conformance/forced/*.

if(NOT TARGET brume_codegen_glslang OR NOT TARGET brume_runtime)
    message(STATUS "brume: conformance/ needs codegen/ and runtime/; not built")
    return()
endif()

add_library(brume_conformance STATIC
    src/adapters.cpp
    src/batch.cpp
    src/measures.cpp
    src/prepare.cpp
    src/backends.cpp
    src/run_check.cpp
    src/report.cpp)
add_library(brume::conformance ALIAS brume_conformance)
target_include_directories(brume_conformance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brume_conformance
    PUBLIC brume_codegen_glslang brume_runtime
    PRIVATE brume_warnings)
# The native float row must compute what the kernels say, one rounding per operation, as the
# code generator's constant folding does (GCC contracts multiply-adds into fma by default).
target_compile_options(brume_conformance PRIVATE -ffp-contract=off)

# Inputs per kernel for the CTest runs: the default batch (the whole check takes ~1-5 s on
# lavapipe/llvmpipe with 2 cores, ~5 s under the asan preset).
set(BRUME_CONFORMANCE_BATCH 1024 CACHE STRING "Inputs per kernel of the CTest conformance runs")

if(NOT BRUME_BUILD_TESTS)
    return()
endif()

set(test_dir ${PROJECT_SOURCE_DIR}/tests/conformance)
file(GLOB conformance_test_sources CONFIGURE_DEPENDS ${test_dir}/test_*.cpp)
list(SORT conformance_test_sources)
add_executable(brume_conformance_tests ${conformance_test_sources})
# gpu_test.hpp: the tests' GPU session and skip convention, shared with the runtime tests.
target_include_directories(brume_conformance_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime)
target_link_libraries(brume_conformance_tests PRIVATE
    brume_conformance brume_doctest_main brume_warnings)
target_compile_options(brume_conformance_tests PRIVATE -ffp-contract=off)
# BRUME_CLI_PATH (the `brume` command, for test_check.cpp) is defined by tools/CMakeLists.txt.
target_compile_definitions(brume_conformance_tests PRIVATE
    BRUME_CONFORMANCE_BATCH=${BRUME_CONFORMANCE_BATCH})
brume_discover_tests(brume_conformance_tests PREFIX "conformance/unit/" TIMEOUT 600 SKIP_77)
