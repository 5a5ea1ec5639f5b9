# brume-demo: prints a table of kernel values in float and double.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/demo.cpp)
    add_executable(brume-demo demo.cpp)
    target_link_libraries(brume-demo PRIVATE brume::brume brume_warnings)

    if(BRUME_BUILD_TESTS)
        # The demo must run to completion (under the sanitizers too, in the asan preset).
        brume_command_test(NAME brume_demo_runs TIMEOUT 120 COMMAND brume-demo)
    endif()
endif()

# brume-numerics: measured float/double error of every kernel against long double; its
# Markdown table is quoted in docs/numerics.md (checked by tests/test_numerics_doc.cpp). The
# kernels' external functions are the code generator's reference media (a header of
# brume_codegen), so it is built with the code generator.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/numerics.cpp AND TARGET brume_codegen)
    add_executable(brume-numerics numerics.cpp)
    target_link_libraries(brume-numerics PRIVATE brume::brume brume_codegen brume_warnings)
    # The measurement, header-only: brume/conformance/numerics.hpp.
    target_include_directories(brume-numerics PRIVATE ${PROJECT_SOURCE_DIR}/conformance/include)

    if(BRUME_BUILD_TESTS)
        # Every kernel on its description's inputs; the full measurement (about a minute in
        # the sanitizer build) runs once, in tests/test_numerics_doc.cpp.
        brume_command_test(NAME brume_numerics_runs COMMAND brume-numerics --markdown --reduced)
    endif()
endif()
