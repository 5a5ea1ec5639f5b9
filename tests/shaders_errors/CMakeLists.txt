# brume_add_shaders' argument errors, one per configure (-D CASE=<case>): each must stop the
# configure step with a message naming what is wrong (tests/CMakeLists.txt checks it). No
# install and no compiler are needed: the checks come before any generation step.
cmake_minimum_required(VERSION 3.25)
project(brume_shaders_errors LANGUAGES NONE)

add_executable(brume::brume-cli IMPORTED)  # stands in for the installed command
set_target_properties(brume::brume-cli PROPERTIES IMPORTED_LOCATION "${CMAKE_COMMAND}")
include(${BRUME_SOURCE_DIR}/cmake/BrumeShaders.cmake)

set(scene ${BRUME_SOURCE_DIR}/examples/scenes/fog.json)
set(header ${BRUME_SOURCE_DIR}/include/brume/phase.hpp)
add_custom_target(app)

if(CASE STREQUAL "missing_scene")
    brume_add_shaders(TARGET app SCENES no_such_scene.json)
elseif(CASE STREQUAL "unknown_format")
    brume_add_shaders(TARGET app SCENES ${scene} FORMATS glsl hlsl)
elseif(CASE STREQUAL "not_a_target")
    brume_add_shaders(TARGET no_such_target SCENES ${scene})
elseif(CASE STREQUAL "unknown_keyword")
    brume_add_shaders(TARGET app SCENE ${scene})
elseif(CASE STREQUAL "nothing_to_generate")
    brume_add_shaders(TARGET app FORMATS glsl)
elseif(CASE STREQUAL "missing_header")
    brume_add_shaders(TARGET app KERNELS no_such_media.hpp)
elseif(CASE STREQUAL "bad_kernel_word")
    brume_add_shaders(TARGET app KERNELS hg-phase)
elseif(CASE STREQUAL "entries_without_header")
    brume_add_shaders(TARGET app KERNELS hg_phase ENTRIES my_pixel)
elseif(CASE STREQUAL "header_without_codegen")
    brume_add_shaders(TARGET app KERNELS ${header})
elseif(CASE STREQUAL "same_scene_name")
    brume_add_shaders(TARGET app SCENES ${scene} ${BRUME_SOURCE_DIR}/tests/shaders_errors/fog.json)
else()
    message(FATAL_ERROR "unknown CASE '${CASE}'")
endif()
