# Benchmarks: speed goals as printed ratios, never as timed tests (Google Benchmark, Debian
# libbenchmark-dev). Added by the root CMakeLists.txt when the renderer is built.
#
# Targets:
#   brume-bench-march           the march kernels against a hand-written loop (ratios, identity)
#   brume-bench-march-noinline  the same without forced inlining (BRUME_NO_FORCE_INLINE)
#   brume_bench_test_handwritten  doctest: the hand-written loop computes the kernels' bits;
#                               CTest prefix "bench/"
# count_instructions.sh prints callgrind instruction-count ratios (load-independent).

# The kernel path and the hand-written path must round alike: no fused multiply-adds.
set(BRUME_BENCH_FP_FLAGS -ffp-contract=off)

find_package(benchmark CONFIG QUIET)
if(NOT BRUME_BUILD_BENCHMARK_PROGRAMS)
    # The sanitizer preset: only the tests below.
elseif(benchmark_FOUND)
    foreach(variant IN ITEMS brume-bench-march brume-bench-march-noinline)
        add_executable(${variant} march_benchmark.cpp)
        target_link_libraries(${variant} PRIVATE brume::brume benchmark::benchmark brume_warnings)
        target_compile_options(${variant} PRIVATE ${BRUME_BENCH_FP_FLAGS})
    endforeach()
    target_compile_definitions(brume-bench-march-noinline PRIVATE BRUME_NO_FORCE_INLINE)
else()
    message(STATUS "brume: Google Benchmark not found (Debian libbenchmark-dev): "
                   "brume-bench-march not built")
endif()

if(BRUME_BUILD_TESTS)
    add_executable(brume_bench_test_handwritten test_handwritten.cpp)
    target_link_libraries(brume_bench_test_handwritten
        PRIVATE brume::brume brume_doctest_main brume_warnings)
    target_compile_options(brume_bench_test_handwritten PRIVATE ${BRUME_BENCH_FP_FLAGS})
    brume_discover_tests(brume_bench_test_handwritten PREFIX "bench/")
endif()

# Scenes: specialised against general shaders on both GPU paths (docs/scenes.md).
if(BRUME_BUILD_BENCHMARK_PROGRAMS AND TARGET brume_render AND BRUME_BUILD_SCENE)
    add_executable(brume-bench-scenes scene_benchmark.cpp)
    target_link_libraries(brume-bench-scenes PRIVATE brume_render brume_scene brume_io brume_warnings)
    target_compile_definitions(brume-bench-scenes PRIVATE BRUME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
