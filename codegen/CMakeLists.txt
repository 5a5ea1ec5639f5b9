# The shader generator: traces brume's kernels with symbolic types, optimises the IR and emits
# GLSL ES 3.00 and SPIR-V (through glslang, validated with SPIRV-Tools). Added by the root
# CMakeLists.txt, which provides brume::brume and brume_warnings. codegen/ uses include/ only;
# the `brume` command that drives it is in tools/.
#
# Targets:
#   brume_codegen          IR, passes, emitters, interpreter, kernel registry (no glslang)
#   brume_codegen_glslang  the one translation unit that includes glslang and SPIRV-Tools
#   brume_codegen_bench    times tracing + emitting the library and glslang's start-up
#   brume_codegen_tests    tests/codegen/test_*.cpp (doctest), registered with CTest

find_package(Threads REQUIRED)        # before glslang (its targets need Threads::Threads)
find_package(glslang CONFIG REQUIRED)
find_package(SPIRV-Tools CONFIG REQUIRED)
find_package(SPIRV-Tools-link CONFIG QUIET)
find_package(SPIRV-Tools-opt CONFIG QUIET)

# Float semantics must match the native instantiation bit for bit (constant folding and the
# interpreter compute what the kernels compute): no contraction into fused multiply-adds.
set(BRUME_CODEGEN_FP_FLAGS -ffp-contract=off)

add_library(brume_codegen STATIC
    src/ir.cpp
    src/symbolic.cpp
    src/passes.cpp
    src/emit_function.cpp
    src/emit_entry.cpp
    src/interp.cpp
    src/library.cpp
    src/scene_shader.cpp)
target_include_directories(brume_codegen PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Each kernel's doc text is its /// comment in include/brume: the headers are embedded into
# library.cpp, which prints those comments into shaders/ (cmake/embed_files.cmake).
file(GLOB brume_kernel_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/brume/*.hpp)
list(SORT brume_kernel_headers)
set(brume_embedded_headers ${CMAKE_CURRENT_BINARY_DIR}/generated/brume_kernel_headers.inc)
add_custom_command(
    OUTPUT ${brume_embedded_headers}
    COMMAND ${CMAKE_COMMAND} "-DFILES=${brume_kernel_headers}" -DOUT=${brume_embedded_headers}
            -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    DEPENDS ${brume_kernel_headers} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    COMMENT "Embedding include/brume/*.hpp (kernel doc comments)"
    VERBATIM)
target_sources(brume_codegen PRIVATE ${brume_embedded_headers})
target_include_directories(brume_codegen PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(brume_codegen PUBLIC brume::brume PRIVATE $<BUILD_INTERFACE:brume_warnings>)
target_compile_options(brume_codegen PRIVATE ${BRUME_CODEGEN_FP_FLAGS})
target_compile_definitions(brume_codegen PUBLIC BRUME_CODEGEN_VERSION="${PROJECT_VERSION}")

add_library(brume_codegen_glslang STATIC src/glslang_backend.cpp src/generate.cpp src/embed.cpp)
target_link_libraries(brume_codegen_glslang
    PUBLIC brume_codegen
    PRIVATE $<BUILD_INTERFACE:brume_warnings> glslang::glslang glslang::SPIRV
            glslang::glslang-default-resource-limits SPIRV-Tools-static)
# glslang is built without RTTI: UBSan's vptr check would need typeinfo for glslang::TShader.
set_source_files_properties(src/glslang_backend.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
if(TARGET SPIRV-Tools-link)
    target_link_libraries(brume_codegen_glslang PRIVATE SPIRV-Tools-link)
endif()
# spirv-opt -O (shader_tools::optimize_spirv): Debian's libspirv-tools-dev ships it.
if(NOT TARGET SPIRV-Tools-opt)
    message(FATAL_ERROR "SPIRV-Tools-opt not found (Debian: spirv-tools)")
endif()
target_link_libraries(brume_codegen_glslang PRIVATE SPIRV-Tools-opt)

# Installed as the package component `codegen` (cmake/brumeConfig.cmake.in): brume::codegen is
# the generator with glslang, brume::codegen_core the part without it. The static libraries'
# private dependencies (glslang, SPIRV-Tools) are link-only in the export; the package config
# finds them again.
add_library(brume::codegen ALIAS brume_codegen_glslang)
set_target_properties(brume_codegen PROPERTIES EXPORT_NAME codegen_core)
set_target_properties(brume_codegen_glslang PROPERTIES EXPORT_NAME codegen)
# A sanitized build installs instrumented static libraries: whoever links them (the generator
# brume_add_shaders builds) needs the sanitizer runtime too.
if(BRUME_SANITIZE)
    target_link_options(brume_codegen INTERFACE $<INSTALL_INTERFACE:-fsanitize=${BRUME_SANITIZE}>)
endif()
install(TARGETS brume_codegen brume_codegen_glslang EXPORT brumeCodegenTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/brume/codegen DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/brume)
install(EXPORT brumeCodegenTargets
    NAMESPACE brume::
    DESTINATION ${BRUME_INSTALL_CMAKEDIR})

add_executable(brume_codegen_bench bench/bench.cpp)
target_link_libraries(brume_codegen_bench PRIVATE brume_codegen_glslang brume_warnings)

if(BRUME_BUILD_TESTS)
    file(GLOB brume_codegen_test_sources CONFIGURE_DEPENDS
        ${PROJECT_SOURCE_DIR}/tests/codegen/test_*.cpp)
    list(SORT brume_codegen_test_sources)
    add_executable(brume_codegen_tests ${brume_codegen_test_sources})
    target_link_libraries(brume_codegen_tests PRIVATE
        brume_codegen_glslang brume_doctest_main brume_warnings)
    target_compile_options(brume_codegen_tests PRIVATE ${BRUME_CODEGEN_FP_FLAGS})
    target_compile_definitions(brume_codegen_tests PRIVATE BRUME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    brume_discover_tests(brume_codegen_tests PREFIX "codegen: ")
endif()
