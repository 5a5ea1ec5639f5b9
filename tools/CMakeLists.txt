# The commands: `brume` (generate, check, render, report, ...), `brume-scenes` and
# `brume-gpu-info`. tools/ is
# the top layer: it may use every module (io/, codegen/, runtime/, conformance/, render/), and no
# module uses it. Added last by the root CMakeLists.txt.
#
# Targets:
#   brume_cli         the command `brume` (CLI11); `brume check` when conformance/ is built
#   brume-scenes      every example scene rendered on every backend and compared (docs/scenes.md)
#   brume-gpu-info    the Vulkan devices and EGL platform the runtime finds here
#   brume_tools_tests tests/tools/test_*.cpp (doctest): the commands run as a user runs them
# CTest also runs `brume check` (conformance/native, /vulkan, /gles, conformance/forced/*) and
# `brume-scenes` (scene/tool/*, scene/forced/*) here, as the commands are built here.

find_package(CLI11 CONFIG REQUIRED)

# The executable is named `brume`; the target is brume_cli because `brume` is the library.
add_executable(brume_cli brume.cpp embed_command.cpp)
set_target_properties(brume_cli PROPERTIES OUTPUT_NAME brume)
target_link_libraries(brume_cli PRIVATE brume_codegen_glslang brume_io CLI11::CLI11 brume_warnings)
# Installed as the imported executable brume::brume-cli, which brume_add_shaders runs.
set_target_properties(brume_cli PROPERTIES EXPORT_NAME brume-cli)
install(TARGETS brume_cli EXPORT brumeToolsTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT brumeToolsTargets NAMESPACE brume:: DESTINATION ${BRUME_INSTALL_CMAKEDIR})
if(TARGET brume_conformance)
    target_link_libraries(brume_cli PRIVATE brume_conformance)
    target_compile_definitions(brume_cli PRIVATE BRUME_HAVE_CONFORMANCE=1)
    # brume report --kernels (kernel_report.cpp, below): the numerics measurement
    # (brume/conformance/numerics.hpp) and conformance's batches and GPU runs.
endif()

# Scene files (brume glsl/spirv SCENE, brume render): scene/, render/ and the runtime.
if(BRUME_BUILD_SCENE AND TARGET brume_render)
    target_sources(brume_cli PRIVATE scene_commands.cpp report_command.cpp web_command.cpp)
    # `brume report --kernels`, where its source is present.
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kernel_report.cpp AND TARGET brume_conformance)
        target_sources(brume_cli PRIVATE kernel_report.cpp)
        target_compile_definitions(brume_cli PRIVATE BRUME_HAVE_KERNEL_REPORT=1)
    endif()
    target_link_libraries(brume_cli PRIVATE brume_scene brume_render)
    # `brume web`: the page's sources (tools/web/) compiled into the command.
    find_package(nlohmann_json 3 CONFIG REQUIRED)
    target_link_libraries(brume_cli PRIVATE nlohmann_json::nlohmann_json)
    set(brume_web_page_files ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html
                             ${CMAKE_CURRENT_SOURCE_DIR}/web/brume.js)
    set(brume_web_page_inc ${CMAKE_CURRENT_BINARY_DIR}/generated/brume_web_page.inc)
    add_custom_command(
        OUTPUT ${brume_web_page_inc}
        COMMAND ${CMAKE_COMMAND} "-DFILES=${brume_web_page_files}" -DOUT=${brume_web_page_inc}
                -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
        DEPENDS ${brume_web_page_files} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
        COMMENT "Embedding tools/web/ (the page of brume web)"
        VERBATIM)
    target_sources(brume_cli PRIVATE ${brume_web_page_inc})
    target_include_directories(brume_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
    target_compile_definitions(brume_cli PRIVATE BRUME_HAVE_SCENES=1)
    target_compile_options(brume_cli PRIVATE -ffp-contract=off)

    add_executable(brume-bake-noise brume_bake_noise.cpp)
    target_link_libraries(brume-bake-noise PRIVATE brume_scene brume_io CLI11::CLI11 brume_warnings)
    target_compile_options(brume-bake-noise PRIVATE -ffp-contract=off)

    add_executable(brume-scenes brume_scenes.cpp)
    target_link_libraries(brume-scenes PRIVATE brume_scene brume_render brume_io CLI11::CLI11
                                               brume_warnings)
    target_compile_definitions(brume-scenes PRIVATE BRUME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_compile_options(brume-scenes PRIVATE -ffp-contract=off)
endif()

if(TARGET brume_runtime)
    add_executable(brume-gpu-info brume_gpu_info.cpp)
    target_link_libraries(brume-gpu-info PRIVATE brume_runtime brume_warnings)
endif()

if(NOT BRUME_BUILD_TESTS)
    return()
endif()

set(cli $<TARGET_FILE:brume_cli>)
# Environments without a GPU driver, for the forced skip paths.
set(no_icd VK_DRIVER_FILES=/nonexistent/brume-no-icd.json
           VK_ICD_FILENAMES=/nonexistent/brume-no-icd.json)
set(no_egl __EGL_VENDOR_LIBRARY_FILENAMES=/nonexistent/brume-no-vendor.json)

# ---------------------------------------------------------------------------------------------
# tests/tools/test_*.cpp: the commands run in a shell, their output, exit codes and files.
# ---------------------------------------------------------------------------------------------
file(GLOB tools_test_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/tools/test_*.cpp)
list(SORT tools_test_sources)
if(NOT (TARGET brume_conformance AND BRUME_BUILD_SCENE AND TARGET brume_render))  # brume report --kernels
    list(REMOVE_ITEM tools_test_sources ${PROJECT_SOURCE_DIR}/tests/tools/test_report_kernels.cpp)
endif()
add_executable(brume_tools_tests ${tools_test_sources})
target_link_libraries(brume_tools_tests PRIVATE
    brume_codegen_glslang brume_io brume_doctest_main brume_warnings)
target_compile_definitions(brume_tools_tests PRIVATE
    BRUME_CLI_PATH="${cli}" BRUME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# test_report_kernels.cpp runs the report's measurements on descriptions of its own.
target_include_directories(brume_tools_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools
                                                     ${PROJECT_SOURCE_DIR}/conformance/include
                                                     ${PROJECT_SOURCE_DIR}/fuzz)
# test_cli_fuzz_regressions.cpp replays the command-line fuzz target (fuzz/, tools/cli.hpp).
target_link_libraries(brume_tools_tests PRIVATE CLI11::CLI11)
if(BRUME_BUILD_SCENE AND TARGET brume_render)
    target_compile_definitions(brume_tools_tests PRIVATE BRUME_HAVE_SCENES=1)
    target_link_libraries(brume_tools_tests PRIVATE nlohmann_json::nlohmann_json)
    # test_readme_images.cpp reads the README's pictures with stb (third-party: no warnings).
    target_sources(brume_tools_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/tools/web_stb.cpp)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/tests/tools/web_stb.cpp PROPERTIES COMPILE_OPTIONS "-w")
    target_include_directories(brume_tools_tests PRIVATE ${BRUME_STB_INCLUDE_DIR})
endif()
add_dependencies(brume_tools_tests brume_cli)
if(TARGET brume-scenes)
    target_compile_definitions(brume_tools_tests PRIVATE
        BRUME_SCENES_PATH="$<TARGET_FILE:brume-scenes>")
    add_dependencies(brume_tools_tests brume-scenes)
endif()
brume_discover_tests(brume_tools_tests PREFIX "tools/")

# tests/tools/web_browser.cpp: the pages of `brume web` in headless Chromium against the GLES
# render; skipped (77) without Chromium, python3 or GLES. One CTest test per page, and one for
# the message pages, each a process with its own browser runs and limits
# (BRUME_WEB_TEST_GROUP), so that a slow or busy machine makes the suite slower, not red. The
# sanitizer build opens two of the examples (the browser's time is the same there; the C++
# around it is what it checks).
if(BRUME_BUILD_SCENE AND TARGET brume_render)
    set(web_stb ${PROJECT_SOURCE_DIR}/tests/tools/web_stb.cpp)
    add_executable(brume_web_browser_tests ${PROJECT_SOURCE_DIR}/tests/tools/web_browser.cpp
                                           ${web_stb})
    set_source_files_properties(${web_stb} PROPERTIES COMPILE_OPTIONS "-w")
    target_include_directories(brume_web_browser_tests PRIVATE
        ${PROJECT_SOURCE_DIR}/tests/runtime ${BRUME_STB_INCLUDE_DIR})
    target_link_libraries(brume_web_browser_tests PRIVATE
        brume_render brume_scene nlohmann_json::nlohmann_json brume_doctest_main brume_warnings)
    set(web_pages cloud fire fog homogeneous_box noise smoke)
    if(BRUME_SANITIZE)
        set(web_pages homogeneous_box noise)  # the quickest to compile
    endif()
    target_compile_definitions(brume_web_browser_tests PRIVATE
        BRUME_CLI_PATH="${cli}" BRUME_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        BRUME_WEB_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/web-browser-out")
    add_dependencies(brume_web_browser_tests brume_cli)
    # A page's browser run takes 10-30 s on an idle machine; each run is killed after 240 s
    # (chromium_timeout_s), the message group has three of them, one after another.
    foreach(page IN LISTS web_pages)
        brume_command_test(NAME tools/web/page/${page} SKIP_77 TIMEOUT 400
            COMMAND brume_web_browser_tests
                "--test-case-exclude=a screenshot of every message page*,a page shows a message*")
        set_property(TEST tools/web/page/${page} APPEND PROPERTY ENVIRONMENT BRUME_WEB_TEST_GROUP=${page})
    endforeach()
    brume_command_test(NAME tools/web/messages SKIP_77 TIMEOUT 900
        COMMAND brume_web_browser_tests
            "--test-case=a screenshot of every message page*,a page shows a message*")
    set_property(TEST tools/web/messages APPEND PROPERTY ENVIRONMENT BRUME_WEB_TEST_GROUP=messages)
endif()
# tests/conformance/test_check.cpp runs `brume check` too.
if(TARGET brume_conformance_tests)
    target_compile_definitions(brume_conformance_tests PRIVATE BRUME_CLI_PATH="${cli}")
    add_dependencies(brume_conformance_tests brume_cli)
endif()

# ---------------------------------------------------------------------------------------------
# `brume check`, one test per backend. A GPU backend without a device exits 77 with
# --skip-unavailable, which CTest reports as Skipped (the reason is in the output: ctest -V).
# ---------------------------------------------------------------------------------------------
if(TARGET brume_conformance)
    # The sanitizer build checks every kernel on a quarter of the inputs (cmake/BrumeTesting.cmake).
    set(check_batch ${BRUME_CONFORMANCE_BATCH})
    if(BRUME_SANITIZE)
        math(EXPR check_batch "(${BRUME_CONFORMANCE_BATCH} + 3) / 4")
    endif()
    brume_command_test(NAME conformance/native SKIP_77 TIMEOUT 600
        COMMAND ${cli} check --backend native --batch ${check_batch})
    brume_command_test(NAME conformance/vulkan SKIP_77 TIMEOUT 600
        COMMAND ${cli} check --backend vulkan --batch ${check_batch} --skip-unavailable)
    brume_command_test(NAME conformance/gles SKIP_77 TIMEOUT 600
        COMMAND ${cli} check --backend gles --batch ${check_batch} --skip-unavailable)

    # The skip and failure paths, forced (each checks the exit code and the output).
    brume_expect_test(NAME conformance/forced/vulkan_without_a_driver_skips
        RC 77 REGEX "SKIPPED.*unavailable.*0 passed, 0 failed" ENV ${no_icd}
        COMMAND ${cli} check --backend vulkan --kernel hg_phase --skip-unavailable)
    brume_expect_test(NAME conformance/forced/vulkan_without_a_driver_fails_unless_asked
        RC 1 REGEX "unavailable" ENV ${no_icd}
        COMMAND ${cli} check --backend vulkan --kernel hg_phase)
    brume_expect_test(NAME conformance/forced/vulkan_missing_requested_device_fails
        RC 2 REGEX "nonexistent-device" ENV BRUME_VULKAN_DEVICE=nonexistent-device
        COMMAND ${cli} check --backend vulkan --kernel hg_phase --skip-unavailable)
    brume_expect_test(NAME conformance/forced/gles_without_egl_vendor_skips
        RC 77 REGEX "SKIPPED.*unavailable.*0 passed, 0 failed" ENV ${no_egl}
        COMMAND ${cli} check --backend gles --kernel hg_phase --skip-unavailable)
    brume_expect_test(NAME conformance/forced/gles_bad_platform_request_fails
        RC 2 REGEX "bogus" ENV BRUME_EGL_PLATFORM=bogus
        COMMAND ${cli} check --backend gles --kernel hg_phase --skip-unavailable)
    brume_expect_test(NAME conformance/forced/unknown_kernel_is_a_usage_error
        RC 2 REGEX "unknown kernel 'no_such_kernel'"
        COMMAND ${cli} check --backend native --kernel no_such_kernel)
endif()

# ---------------------------------------------------------------------------------------------
# `brume embed` (brume_add_shaders' step): bad input exits 2 naming it, and writes nothing.
# ---------------------------------------------------------------------------------------------
set(embed_out ${CMAKE_CURRENT_BINARY_DIR}/embed-refused)
set(embed_check "test ! -e ${embed_out}")
brume_expect_test(NAME tools/embed/unknown_kernel_is_refused_and_nothing_written
    RC 0 REGEX "unknown kernel 'no_such_kernel'; valid kernels: .*hg_phase"
    COMMAND sh -c "rm -rf ${embed_out}; ${cli} embed --out-dir ${embed_out} --header ${embed_out}/h.hpp --namespace n --set s --kernel no_such_kernel; test $? -eq 2 && ${embed_check}")
brume_expect_test(NAME tools/embed/bad_namespace_is_refused
    RC 2 REGEX "namespace 'a b' is not a C\\+\\+ namespace name"
    COMMAND ${cli} embed --out-dir ${embed_out} --header ${embed_out}/h.hpp --namespace "a b"
            --set s --kernel hg_phase)
if(BRUME_BUILD_SCENE AND TARGET brume_render)
    brume_expect_test(NAME tools/embed/missing_scene_is_refused
        RC 2 REGEX "no_such_scene.json: the scene file cannot be opened"
        COMMAND ${cli} embed --out-dir ${embed_out} --header ${embed_out}/h.hpp --namespace n
                --scene ${CMAKE_CURRENT_BINARY_DIR}/no_such_scene.json)
endif()

# ---------------------------------------------------------------------------------------------
# Scenes: the shipped cloud grid is what brume-bake-noise writes today.
# ---------------------------------------------------------------------------------------------
if(TARGET brume-bake-noise)
    brume_command_test(NAME scene/tool/cloud_nrrd_is_the_baked_noise_scene
        COMMAND sh -c "$<TARGET_FILE:brume-bake-noise> ${PROJECT_SOURCE_DIR}/examples/scenes/noise.json -o ${CMAKE_CURRENT_BINARY_DIR}/cloud-baked.nrrd && cmp ${CMAKE_CURRENT_BINARY_DIR}/cloud-baked.nrrd ${PROJECT_SOURCE_DIR}/examples/scenes/cloud.nrrd")
endif()
if(TARGET brume-scenes)
    # The main job end to end: every example's shaders, renders on all three backends, compared.
    brume_command_test(NAME scene/tool/brume-scenes_renders_every_example_on_every_backend
        SKIP_77 TIMEOUT 900
        COMMAND brume-scenes --out-dir ${CMAKE_CURRENT_BINARY_DIR}/brume-scenes-out)
    # Without a Vulkan driver: native and GLES still render and compare, Vulkan is reported as
    # unavailable with the reason, and the exit status is 77 (skipped), not 0.
    brume_expect_test(NAME scene/forced/brume-scenes_without_vulkan_reports_skipped
        RC 77 TIMEOUT 600 ENV ${no_icd}
        REGEX "Vulkan: SKIPPED \\(brume::gpu \\(vulkan\\): .*\\[unavailable\\]\\).*GLES vs native.* 0 comparison\\(s\\) failed"
        COMMAND $<TARGET_FILE:brume-scenes> --out-dir ${CMAKE_CURRENT_BINARY_DIR}/brume-scenes-no-vulkan
                ${PROJECT_SOURCE_DIR}/examples/scenes/noise.json)
endif()
