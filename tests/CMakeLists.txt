# Unit tests: every tests/test_<stem>.cpp becomes the executable brume_test_<stem>, and each of
# its doctest TEST_CASEs becomes one CTest test named "<stem>/<test case name>".

# The test helpers (brume_doctest_main, brume_discover_tests, brume_command_test) are in
# cmake/BrumeTesting.cmake.

file(GLOB brume_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(SORT brume_test_sources)
# brume/conformance/numerics.hpp (test_numerics_doc, test_stability), a header of conformance/,
# evaluates the kernels with the code generator's reference media (brume/codegen/reference_media.hpp).
if(NOT TARGET brume_codegen)
    list(REMOVE_ITEM brume_test_sources ${CMAKE_CURRENT_SOURCE_DIR}/test_numerics_doc.cpp
                                        ${CMAKE_CURRENT_SOURCE_DIR}/test_stability.cpp)
endif()

foreach(source IN LISTS brume_test_sources)
    get_filename_component(stem ${source} NAME_WE)
    string(REGEX REPLACE "^test_" "" stem ${stem})
    set(target brume_test_${stem})

    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE brume::brume brume_doctest_main brume_warnings)
    target_compile_definitions(${target} PRIVATE BRUME_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 BRUME_CMAKE_COMMAND="${CMAKE_COMMAND}")

    if(stem STREQUAL "dependencies")
        # Reads this build tree's CMakeCache.txt, dependency files and link lines.
        target_compile_definitions(${target} PRIVATE BRUME_BINARY_DIR="${PROJECT_BINARY_DIR}")
    endif()
    if(stem STREQUAL "numerics_doc" OR stem STREQUAL "stability")
        # The measurement that docs/numerics.md quotes: header-only, so its include folder and
        # the code generator (reference media) without the conformance library's GPU runtime.
        target_link_libraries(${target} PRIVATE brume_codegen)
        target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/conformance/include)
    endif()

    brume_discover_tests(${target} PREFIX "${stem}/")
endforeach()

# Installs this build tree to a scratch prefix, then configures, builds and runs the tiny
# project in tests/consumer against it through find_package(brume CONFIG REQUIRED).
brume_command_test(NAME install_and_consume
    COMMAND ${CMAKE_COMMAND}
        -D BRUME_BINARY_DIR=${PROJECT_BINARY_DIR}
        -D CONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
        -D WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_and_consume
        -D CONFIG=$<CONFIG>
        -D GENERATOR=${CMAKE_GENERATOR}
        -D CXX_COMPILER=${CMAKE_CXX_COMPILER}
        -P ${PROJECT_SOURCE_DIR}/cmake/InstallAndConsume.cmake)
set_tests_properties(install_and_consume PROPERTIES
    SKIP_REGULAR_EXPRESSION "install_and_consume: SKIPPED")

# brume_add_shaders' bad arguments stop the configure step with a message naming the problem
# (tests/shaders_errors: one configure per case, no compiler).
foreach(case_and_regex IN ITEMS
        "missing_scene|scene file '[^']*no_such_scene.json' does not exist"
        "unknown_format|unknown FORMATS value 'hlsl'; the formats are: glsl, spirv"
        "not_a_target|'no_such_target' is not a target"
        "unknown_keyword|unexpected arguments 'SCENE.*the keywords are SCENES"
        "nothing_to_generate|nothing to generate; give SCENES, KERNELS or ENTRIES"
        "missing_header|kernel header '[^']*no_such_media.hpp' does not exist"
        "bad_kernel_word|KERNELS 'hg-phase' is neither a kernel name nor a header"
        "entries_without_header|ENTRIES names kernels of your own headers"
        "header_without_codegen|find_package\\(brume CONFIG REQUIRED COMPONENTS codegen\\)"
        "same_scene_name|two scenes are named 'fog'")
    string(REPLACE "|" ";" parts "${case_and_regex}")
    list(GET parts 0 case)
    list(GET parts 1 regex)
    string(REPLACE " " "[ \t]+" regex "${regex}")  # CMake wraps long messages
    brume_expect_test(NAME brume_add_shaders/errors/${case} RC 1 REGEX "${regex}"
        COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/shaders_errors
            -B ${CMAKE_CURRENT_BINARY_DIR}/shaders_errors/${case}
            -D BRUME_SOURCE_DIR=${PROJECT_SOURCE_DIR} -D CASE=${case})
endforeach()
