# brume_runtime: a small GPU runtime for running brume's generated shaders and checking them
# against the native instantiation. Namespace brume::gpu; headers in runtime/include/brume/gpu/.
#
#   vulkan.hpp  Vulkan compute: SPIR-V + storage buffers + push constants, read back.
#   gles.hpp    EGL + OpenGL ES 3: a fragment shader over a W x H RGBA32F target, read back.
#   error.hpp   gpu::error / gpu::shader_error; kind::unavailable means "no GPU API here".
#
# The Vulkan loader, libEGL and libGLESv2 are opened at run time with dlopen, so the library
# needs only their headers to build and programs using it start on machines without them.
# runtime/ depends on nothing else of brume's; its command brume-gpu-info is in tools/.

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

find_path(BRUME_VULKAN_INCLUDE_DIR vulkan/vulkan.h REQUIRED
          DOC "Vulkan headers (Debian: libvulkan-dev)")
# Headers only; see the note above. CMake 3.25's FindOpenGL has no GLES3 component, so pkg-config.
pkg_check_modules(BRUME_EGL_GLES REQUIRED egl glesv2)

# SPIRV-Tools validates modules before the driver sees them (drivers may crash on invalid
# SPIR-V). Debian's package exports only the static library.
find_package(SPIRV-Tools CONFIG QUIET)
if(NOT TARGET SPIRV-Tools-static)
    message(WARNING "brume_runtime: SPIRV-Tools not found (Debian: spirv-tools); SPIR-V is "
                    "checked structurally only before it reaches the Vulkan driver")
endif()

add_library(brume_runtime STATIC
    src/device_time.cpp
    src/error.cpp
    src/image.cpp
    src/session.cpp
    src/gles.cpp
    src/gles_display.cpp
    src/gles_loader.cpp
    src/gles_program.cpp
    src/gles_uniforms.cpp
    src/spirv_interface.cpp
    src/vulkan_device.cpp
    src/vulkan_jobs.cpp
    src/vulkan_loader.cpp)
add_library(brume::runtime ALIAS brume_runtime)
target_compile_features(brume_runtime PUBLIC cxx_std_20)
target_include_directories(brume_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(brume_runtime SYSTEM PRIVATE
    ${BRUME_VULKAN_INCLUDE_DIR} ${BRUME_EGL_GLES_INCLUDE_DIRS})
target_link_libraries(brume_runtime PRIVATE brume_warnings ${CMAKE_DL_LIBS} Threads::Threads)
if(TARGET SPIRV-Tools-static)
    target_link_libraries(brume_runtime PRIVATE SPIRV-Tools-static)
    target_compile_definitions(brume_runtime PRIVATE BRUME_HAVE_SPIRV_TOOLS=1)
endif()

# ---------------------------------------------------------------------------------------------
# Tests: tests/runtime/test_<stem>.cpp -> brume_runtime_test_<stem>; each doctest TEST_CASE is
# the CTest test "runtime/<stem>/<name>". A test that finds no GPU API exits with 77 and is
# reported as SKIPPED (tests/runtime/gpu_test.hpp).
# ---------------------------------------------------------------------------------------------
if(NOT BRUME_BUILD_TESTS)
    return()
endif()

find_program(BRUME_GLSLANG_VALIDATOR glslangValidator REQUIRED
             DOC "glslangValidator (Debian: glslang-tools), compiles tests/runtime/*.comp")

set(test_dir ${PROJECT_SOURCE_DIR}/tests/runtime)
set(spirv_dir ${CMAKE_CURRENT_BINARY_DIR}/generated/spirv)

# tests/runtime/<name>.comp -> generated/spirv/<name>.spv.h declaring
# `const uint32_t brume_<name>_spv[]`, SPIR-V 1.0 for Vulkan 1.0.
file(GLOB compute_shaders CONFIGURE_DEPENDS ${test_dir}/*.comp)
set(spirv_headers "")
foreach(shader IN LISTS compute_shaders)
    get_filename_component(name ${shader} NAME_WE)
    set(header ${spirv_dir}/${name}.spv.h)
    add_custom_command(
        OUTPUT ${header}
        COMMAND ${CMAKE_COMMAND} -E make_directory ${spirv_dir}
        COMMAND ${BRUME_GLSLANG_VALIDATOR} -V --target-env vulkan1.0 --quiet
                --vn brume_${name}_spv -o ${header} ${shader}
        DEPENDS ${shader}
        COMMENT "glslangValidator: tests/runtime/${name}.comp -> SPIR-V"
        VERBATIM)
    list(APPEND spirv_headers ${header})
endforeach()
add_custom_target(brume_runtime_test_spirv DEPENDS ${spirv_headers})

file(GLOB runtime_tests CONFIGURE_DEPENDS ${test_dir}/test_*.cpp)
list(SORT runtime_tests)
foreach(source IN LISTS runtime_tests)
    get_filename_component(stem ${source} NAME_WE)
    string(REGEX REPLACE "^test_" "" stem ${stem})
    set(target brume_runtime_test_${stem})
    add_executable(${target} ${source})
    add_dependencies(${target} brume_runtime_test_spirv)
    target_include_directories(${target} PRIVATE ${test_dir} ${CMAKE_CURRENT_BINARY_DIR}/generated)
    target_link_libraries(${target} PRIVATE brume_runtime brume_doctest_main brume_warnings)
    brume_discover_tests(${target} PREFIX "runtime/${stem}/" SKIP_77)
endforeach()

# brume-bench-gpu-clocks (benchmarks/gpu_clocks.cpp): whether the GPU clocks follow eight
# times the work, printed as ratios; the runtime tests hold only what does not depend on load.
if(BRUME_BUILD_BENCHMARK_PROGRAMS)
    add_executable(brume-bench-gpu-clocks ${PROJECT_SOURCE_DIR}/benchmarks/gpu_clocks.cpp)
    add_dependencies(brume-bench-gpu-clocks brume_runtime_test_spirv)
    target_include_directories(brume-bench-gpu-clocks PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated ${test_dir})
    target_link_libraries(brume-bench-gpu-clocks PRIVATE brume_runtime brume_warnings)
    # It runs and prints a ratio per clock; the figures are not judged (they follow the load).
    brume_expect_test(NAME bench/gpu_clocks_runs RC 0 REGEX "x[0-9.]+ for x8 work"
        COMMAND $<TARGET_FILE:brume-bench-gpu-clocks>)
endif()

# The skip and failure paths, forced: each runs one test case of a test executable in an
# environment without a driver (or with a bad request) and checks its exit code and output.
#   no Vulkan ICD          -> exit 77 and "SKIPPED: ... [unavailable]"
#   BRUME_VULKAN_DEVICE=x  -> exit 1 (test failure) naming the request and listing devices
#   no EGL vendor library  -> exit 77
#   BRUME_EGL_PLATFORM=x   -> exit 1 naming the request
function(brume_runtime_expect name target test_case rc regex)
    brume_expect_test(NAME runtime/forced/${name} RC ${rc} REGEX "${regex}" ENV ${ARGN}
        COMMAND $<TARGET_FILE:${target}> "--test-case=${test_case}")
endfunction()

if(TARGET brume_runtime_test_vulkan)
    set(no_icd VK_DRIVER_FILES=/nonexistent/brume-no-icd.json
               VK_ICD_FILENAMES=/nonexistent/brume-no-icd.json)
    brume_runtime_expect(vulkan_without_a_driver_skips brume_runtime_test_vulkan
        "vulkan device creation reports a name and a driver" 77
        "SKIPPED: brume::gpu \\(vulkan\\): create instance: .*VK_ERROR_INCOMPATIBLE_DRIVER.*\\[unavailable\\]"
        ${no_icd})
    brume_runtime_expect(vulkan_missing_requested_device_fails brume_runtime_test_vulkan
        "vulkan device creation reports a name and a driver" 1
        "BRUME_VULKAN_DEVICE=\"nonexistent-device\" matches no Vulkan device.*the devices are:"
        BRUME_VULKAN_DEVICE=nonexistent-device)
endif()
if(TARGET brume_runtime_test_gles)
    brume_runtime_expect(gles_without_egl_vendor_skips brume_runtime_test_gles
        "gles context reports its renderer and version" 77
        "SKIPPED: brume::gpu \\(gles\\): .*\\[unavailable\\]"
        __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/brume-no-vendor.json)
    brume_runtime_expect(gles_bad_platform_request_fails brume_runtime_test_gles
        "gles context reports its renderer and version" 1
        "BRUME_EGL_PLATFORM=\"bogus\" is not one of"
        BRUME_EGL_PLATFORM=bogus)
endif()
