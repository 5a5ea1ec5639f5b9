# Test helpers shared by every test folder (tests/, and the tests of io/, codegen/, runtime/,
# conformance/, render/ and tools/). Included once by the root CMakeLists.txt when
# BRUME_BUILD_TESTS is ON, after brume_warnings exists.
#
#   brume_doctest_main                 the one doctest runner every test executable links
#   BRUME_TEST_ENVIRONMENT             environment of every test (LeakSanitizer suppressions)
#   brume_discover_tests(<target> PREFIX <p> [TIMEOUT <s>] [SKIP_77] [LABELS_FROM_SUITES])
#                                      one CTest test per doctest TEST_CASE, named <p><case>;
#                                      LABELS_FROM_SUITES: each labelled by its doctest suite
#   brume_command_test(NAME <n> [SKIP_77] [TIMEOUT <s>] COMMAND <exe> <arg>...)
#                                      runs a command; it passes when it exits with 0
#   brume_expect_test(NAME <n> RC <code> REGEX <re> [ENV <VAR=value>...] [TIMEOUT <s>]
#                     COMMAND <exe> <arg>...)
#                                      runs a command and checks its exit code and output
#                                      (cmake/ExpectCommand.cmake)
# Each gets BRUME_TEST_ENVIRONMENT and a timeout (300 s unless given).
#
# The label `timing`: a test whose verdict depends on how fast this machine runs it (a wall-clock
# bound, not a count or a value), and so may fail on a loaded machine with nothing wrong. The
# test presets (CMakePresets.json), hence scripts/test and CI, exclude it; run those tests with
# `ctest --test-dir build/release -L timing` on an idle machine. In C++ such a test case is in
# the doctest suite "timing" (`TEST_CASE("..." * doctest::test_suite("timing"))`) of an
# executable discovered with LABELS_FROM_SUITES.
#
# BRUME_LEAN_TESTS: the asan test preset (CMakePresets.json) sets this environment variable, and
# the slowest tests then do less of the same work under the sanitizers: smaller images, fewer
# draws, cheaper scenes for the report sweeps, every 8th extra sample of the numerics
# measurement. Every test still runs and still asserts what can fail; the figures that need the
# full work (docs/numerics.md's twofold bound, its sample counts) are checked by the release
# preset, which runs everything in full. Where a test is a command line, the sanitizer build
# (BRUME_SANITIZE) passes the smaller work itself (`brume check --batch`, tools/CMakeLists.txt).
include_guard(GLOBAL)

find_package(doctest CONFIG REQUIRED)
include(doctest)

# Under AddressSanitizer, LeakSanitizer reports allocations that Mesa (lavapipe, llvmpipe, its
# LLVM JIT and the glvnd dispatch) keeps until the process ends. tests/runtime/lsan.supp
# suppresses leaks whose stack passes through those libraries only; our own code stays checked.
# The asan test preset (CMakePresets.json) also sets ASAN_OPTIONS=...:intercept_tls_get_addr=0:
# with the interception, LeakSanitizer's scan of a thread's dynamic TLS at exit took a bogus
# block for one of Mesa's modules (recorded through __tls_get_addr; Mesa 22.3 uses TLS
# descriptors) and its tracer crashed ("Tracer caught signal 11" after "DTLS 10 at 0x9b86-..."),
# depending only on how a test binary happened to be laid out. brume's own thread_local values
# live in the executables' static TLS, which is still scanned.
set(BRUME_TEST_ENVIRONMENT "")
if(BRUME_SANITIZE MATCHES "address")
    set(BRUME_TEST_ENVIRONMENT
        "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/runtime/lsan.supp:print_suppressions=0")
endif()

add_library(brume_doctest_main STATIC ${PROJECT_SOURCE_DIR}/tests/doctest_main.cpp)
target_link_libraries(brume_doctest_main PUBLIC doctest::doctest PRIVATE brume_warnings)
target_compile_features(brume_doctest_main PUBLIC cxx_std_20)

# SKIP_77: a test case that finds no GPU API ends the process with exit code 77
# (tests/runtime/gpu_test.hpp), which CTest then reports as skipped, not passed.
function(brume_discover_tests target)
    cmake_parse_arguments(PARSE_ARGV 1 arg "SKIP_77;LABELS_FROM_SUITES" "PREFIX;TIMEOUT" "")
    if(NOT DEFINED arg_PREFIX)
        message(FATAL_ERROR "brume_discover_tests(${target}): PREFIX is required")
    endif()
    if(NOT arg_TIMEOUT)
        set(arg_TIMEOUT 300)
    endif()
    set(properties TIMEOUT ${arg_TIMEOUT})
    if(arg_SKIP_77)
        list(APPEND properties SKIP_RETURN_CODE 77)
    endif()
    if(BRUME_TEST_ENVIRONMENT)
        list(APPEND properties ENVIRONMENT "${BRUME_TEST_ENVIRONMENT}")
    endif()
    # ADD_LABELS runs the executable once per test case at build time: only where asked.
    set(add_labels 0)
    if(arg_LABELS_FROM_SUITES)
        set(add_labels 1)
    endif()
    doctest_discover_tests(${target}
        TEST_PREFIX "${arg_PREFIX}"
        WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
        ADD_LABELS ${add_labels}
        PROPERTIES ${properties})
endfunction()

# SKIP_77: the command exits with 77 when it finds no GPU API (`brume check --skip-unavailable`,
# brume-scenes), which CTest then reports as skipped.
function(brume_command_test)
    cmake_parse_arguments(PARSE_ARGV 0 arg "SKIP_77" "NAME;TIMEOUT" "COMMAND")
    foreach(required NAME COMMAND)
        if(NOT DEFINED arg_${required})
            message(FATAL_ERROR "brume_command_test: ${required} is required")
        endif()
    endforeach()
    if(NOT arg_TIMEOUT)
        set(arg_TIMEOUT 300)
    endif()
    add_test(NAME ${arg_NAME} COMMAND ${arg_COMMAND})
    set_tests_properties(${arg_NAME} PROPERTIES TIMEOUT ${arg_TIMEOUT})
    if(arg_SKIP_77)
        set_tests_properties(${arg_NAME} PROPERTIES SKIP_RETURN_CODE 77)
    endif()
    if(BRUME_TEST_ENVIRONMENT)
        set_tests_properties(${arg_NAME} PROPERTIES ENVIRONMENT "${BRUME_TEST_ENVIRONMENT}")
    endif()
endfunction()

# The environment (no Vulkan driver, no EGL vendor, a bad device request) is the CTest test's
# ENVIRONMENT and is inherited by the command. The regex is matched against stdout and stderr
# together, newlines folded into spaces.
function(brume_expect_test)
    cmake_parse_arguments(PARSE_ARGV 0 arg "" "NAME;RC;REGEX;TIMEOUT" "ENV;COMMAND")
    foreach(required NAME RC REGEX COMMAND)
        if(NOT DEFINED arg_${required})
            message(FATAL_ERROR "brume_expect_test: ${required} is required")
        endif()
    endforeach()
    if(NOT arg_TIMEOUT)
        set(arg_TIMEOUT 300)
    endif()
    add_test(NAME ${arg_NAME}
        COMMAND ${CMAKE_COMMAND}
            "-DCOMMAND=${arg_COMMAND}"
            "-DEXPECT_RC=${arg_RC}"
            "-DEXPECT_REGEX=${arg_REGEX}"
            -P ${PROJECT_SOURCE_DIR}/cmake/ExpectCommand.cmake)
    set(environment ${arg_ENV} ${BRUME_TEST_ENVIRONMENT})
    set_tests_properties(${arg_NAME} PROPERTIES TIMEOUT ${arg_TIMEOUT})
    if(environment)
        set_tests_properties(${arg_NAME} PROPERTIES ENVIRONMENT "${environment}")
    endif()
endfunction()
