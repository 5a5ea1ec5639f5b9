# brume_render: scenes rendered natively, on Vulkan (lavapipe in CI) and on GLES (llvmpipe),
# from one pixel template (brume/scene_render.hpp); the GPU images are compared with the native
# float render; brume report's measurements. Added by the root CMakeLists.txt when the code
# generator and the runtime are built. See docs/render.md.
#
# Targets:
#   brume_render         native renderer, pixel shaders (traced + emitted + compiled), runners,
#                        image comparison, PNG / PFM files
#   brume_render_test_*  tests/render/test_*.cpp (doctest), CTest prefix "render/"
# The commands that use it (brume render, brume report, brume-scenes) and their end-to-end tests
# are in tools/.

find_package(Threads REQUIRED)
find_path(BRUME_STB_INCLUDE_DIR stb/stb_image_write.h REQUIRED
          DOC "stb headers (Debian: libstb-dev)")

# The native render must compute what the kernels say, operation by operation (as the code
# generator's constant folding and interpreter do): no fused multiply-adds.
set(BRUME_RENDER_FP_FLAGS -ffp-contract=off)

add_library(brume_render STATIC src/image.cpp src/pixel_shaders.cpp src/scene_renderer.cpp
    src/report.cpp src/report_estimate.cpp src/report_svg.cpp src/stb_write.cpp)
target_include_directories(brume_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(brume_render SYSTEM PRIVATE ${BRUME_STB_INCLUDE_DIR})
target_link_libraries(brume_render
    PUBLIC brume::brume brume_codegen_glslang brume::runtime
    PRIVATE brume_io brume_warnings Threads::Threads)
target_compile_options(brume_render PRIVATE ${BRUME_RENDER_FP_FLAGS})
# Third-party code: stb_image_write is compiled without our warnings.
set_source_files_properties(src/stb_write.cpp PROPERTIES COMPILE_OPTIONS "-w")

if(NOT BRUME_BUILD_TESTS)
    return()
endif()

# ---------------------------------------------------------------------------------------------
# Tests: tests/render/test_<stem>.cpp -> brume_render_test_<stem>; each doctest TEST_CASE is the
# CTest test "render/<stem>/<name>". A GPU test that finds no device exits with 77 and CTest
# reports it as skipped, with the reason in its output (tests/runtime/gpu_test.hpp).
# ---------------------------------------------------------------------------------------------
set(test_dir ${PROJECT_SOURCE_DIR}/tests/render)
file(GLOB render_tests CONFIGURE_DEPENDS ${test_dir}/test_*.cpp)
list(SORT render_tests)
foreach(source IN LISTS render_tests)
    get_filename_component(stem ${source} NAME_WE)
    string(REGEX REPLACE "^test_" "" stem ${stem})
    set(target brume_render_test_${stem})
    add_executable(${target} ${source})
    target_include_directories(${target} PRIVATE ${test_dir} ${PROJECT_SOURCE_DIR}/tests/runtime)
    target_include_directories(${target} SYSTEM PRIVATE ${BRUME_STB_INCLUDE_DIR})
    target_link_libraries(${target} PRIVATE brume_render brume_io brume_doctest_main brume_warnings)
    if(TARGET brume_conformance)  # conformance::bounded, the derived GPU error bounds
        target_link_libraries(${target} PRIVATE brume_conformance)
    endif()
    if(BRUME_BUILD_SCENE)  # the example scene files (scene/ is added after render/)
        target_link_libraries(${target} PRIVATE brume_scene)
        target_compile_definitions(${target} PRIVATE BRUME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    endif()
    target_compile_options(${target} PRIVATE ${BRUME_RENDER_FP_FLAGS})
    target_compile_definitions(${target} PRIVATE
        BRUME_RENDER_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/test-output")
    if(stem STREQUAL "report")  # a case in the doctest suite "timing" (cmake/BrumeTesting.cmake)
        brume_discover_tests(${target} PREFIX "render/${stem}/" TIMEOUT 600 SKIP_77 LABELS_FROM_SUITES)
    else()
        brume_discover_tests(${target} PREFIX "render/${stem}/" TIMEOUT 600 SKIP_77)
    endif()
endforeach()

# The skip path, forced: without a Vulkan ICD or an EGL vendor library the GPU comparisons must
# be reported as skipped (exit 77) with the reason, never as passed.
if(TARGET brume_render_test_gpu)
    brume_expect_test(NAME render/forced/vulkan_without_a_driver_skips
        RC 77 TIMEOUT 600
        REGEX "SKIPPED: brume::gpu \\(vulkan\\): .*\\[unavailable\\]"
        ENV VK_DRIVER_FILES=/nonexistent/brume-no-icd.json
            VK_ICD_FILENAMES=/nonexistent/brume-no-icd.json
        COMMAND $<TARGET_FILE:brume_render_test_gpu>
            "--test-case=integer hashes match native bit for bit on 10^5 values<vulkan>")
    brume_expect_test(NAME render/forced/gles_without_egl_vendor_skips
        RC 77 TIMEOUT 600
        REGEX "SKIPPED: brume::gpu \\(gles\\): .*\\[unavailable\\]"
        ENV __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/brume-no-vendor.json
        COMMAND $<TARGET_FILE:brume_render_test_gpu>
            "--test-case=integer hashes match native bit for bit on 10^5 values<gles>")
endif()
