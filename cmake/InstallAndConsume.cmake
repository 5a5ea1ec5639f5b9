# cmake -P script behind the `install_and_consume` test.
#
#   cmake -D BRUME_BINARY_DIR=<brume build tree> -D CONSUMER_SOURCE_DIR=<tests/consumer>
#         -D WORK_DIR=<scratch dir> [-D CONFIG=<config>] [-D GENERATOR=<generator>]
#         [-D CXX_COMPILER=<compiler>] -P InstallAndConsume.cmake
#
# 1. installs the brume build tree to WORK_DIR/prefix (cmake --install);
# 2. configures tests/consumer against that prefix only (CMAKE_PREFIX_PATH) and builds it;
# 3. checks that the package was found under the prefix;
# 4. checks that the generated shaders are rebuilt when the scene file changes, not otherwise;
# 5. runs the consumer program, whose build generated shaders with brume_add_shaders
#    (tests/consumer/CMakeLists.txt), on GLES and Vulkan;
# 6. runs it again without a Vulkan driver: its Vulkan checks must say SKIPPED (exit 77).
# Any failing step ends the script with FATAL_ERROR, which fails the test.
cmake_minimum_required(VERSION 3.25)

foreach(var IN ITEMS BRUME_BINARY_DIR CONSUMER_SOURCE_DIR WORK_DIR)
    if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
        message(FATAL_ERROR "InstallAndConsume.cmake: -D ${var}=... is required")
    endif()
endforeach()
if(NOT CONFIG)
    set(CONFIG Release)
endif()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run_step what)
    message(STATUS "install_and_consume: ${what}")
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "install_and_consume: '${what}' failed (${rc})")
    endif()
endfunction()

run_step("install to ${prefix}"
    ${CMAKE_COMMAND} --install ${BRUME_BINARY_DIR} --prefix ${prefix} --config ${CONFIG})

# The components: find_package(brume) needs none of the generator's dependencies, and the
# codegen component without them fails naming the missing one.
set(hide_generator_deps -D CMAKE_DISABLE_FIND_PACKAGE_glslang=ON
                        -D CMAKE_DISABLE_FIND_PACKAGE_SPIRV-Tools=ON)
set(components_args -S ${CONSUMER_SOURCE_DIR}/../package_components -D CMAKE_PREFIX_PATH=${prefix}
                    -D CMAKE_FIND_USE_PACKAGE_REGISTRY=OFF ${hide_generator_deps})
if(GENERATOR)
    list(APPEND components_args -G ${GENERATOR})
endif()
run_step("find_package(brume) without the generator's dependencies"
    ${CMAKE_COMMAND} ${components_args} -B ${WORK_DIR}/components-header-only -D CASE=header_only)
execute_process(COMMAND ${CMAKE_COMMAND} ${components_args} -B ${WORK_DIR}/components-codegen
                        -D CASE=codegen
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REPLACE "\n" " " flat "${out}${err}")
if(rc EQUAL 0 OR NOT flat MATCHES "codegen component needs:[ ]+glslang")
    message(FATAL_ERROR "install_and_consume: COMPONENTS codegen without glslang should fail "
                        "naming it (${rc}):\n${out}${err}")
endif()
message(STATUS "install_and_consume: the codegen component is optional and names what it lacks")

# The consumer's scene is a copy, so that step 4 can touch it.
set(scene ${WORK_DIR}/scene/noise.json)
file(COPY ${CONSUMER_SOURCE_DIR}/../../examples/scenes/noise.json DESTINATION ${WORK_DIR}/scene)

set(configure_args
    -S ${CONSUMER_SOURCE_DIR} -B ${consumer_build} -D BRUME_CONSUMER_SCENE=${scene}
    -D CMAKE_PREFIX_PATH=${prefix}
    -D CMAKE_BUILD_TYPE=${CONFIG}
    -D CMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(GENERATOR)
    list(APPEND configure_args -G ${GENERATOR})
endif()
if(CXX_COMPILER)
    list(APPEND configure_args -D CMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
run_step("configure consumer" ${CMAKE_COMMAND} ${configure_args})

# The package must come from the scratch prefix, not from the source or build tree.
file(STRINGS ${consumer_build}/CMakeCache.txt brume_dir_line REGEX "^brume_DIR:")
string(REGEX REPLACE "^brume_DIR:[A-Z]+=" "" brume_dir "${brume_dir_line}")
file(REAL_PATH "${brume_dir}" brume_dir)
file(REAL_PATH "${prefix}" real_prefix)
string(FIND "${brume_dir}/" "${real_prefix}/" at)
if(NOT at EQUAL 0)
    message(FATAL_ERROR "install_and_consume: brume was found at '${brume_dir}', "
                        "not under the install prefix '${real_prefix}'")
endif()

run_step("build consumer" ${CMAKE_COMMAND} --build ${consumer_build} --config ${CONFIG})

if(EXISTS ${consumer_build}/${CONFIG}/brume_consumer)
    set(consumer_exe ${consumer_build}/${CONFIG}/brume_consumer)
else()
    set(consumer_exe ${consumer_build}/brume_consumer)
endif()
# 4. brume_add_shaders' outputs are up to date after a build, and a changed scene file
#    regenerates its shaders (and only those).
function(build_output var)
    execute_process(COMMAND ${CMAKE_COMMAND} --build ${consumer_build} --config ${CONFIG}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "install_and_consume: rebuilding the consumer failed:\n${out}${err}")
    endif()
    set(${var} "${out}${err}" PARENT_SCOPE)
endfunction()
build_output(again)
if(again MATCHES "brume: generating")
    message(FATAL_ERROR "install_and_consume: a second build regenerated shaders:\n${again}")
endif()
file(TOUCH ${scene})
build_output(touched)
if(NOT touched MATCHES "generating the shaders of brume_consumer \\(scenes"
   OR touched MATCHES "its own kernels")
    message(FATAL_ERROR "install_and_consume: touching the scene file should regenerate its "
                        "shaders and no others:\n${touched}")
endif()
message(STATUS "install_and_consume: the shaders regenerate when the scene file changes, not otherwise")

# 77: the consumer found no EGL/GLES 3 context or no Vulkan driver for its GPU checks (it says
# which; the test reports SKIPPED).
message(STATUS "install_and_consume: run consumer")
execute_process(COMMAND ${consumer_exe} RESULT_VARIABLE rc)
set(skipped FALSE)
if(rc EQUAL 77)
    set(skipped TRUE)
elseif(NOT rc EQUAL 0)
    message(FATAL_ERROR "install_and_consume: 'run consumer' failed (${rc})")
endif()

# 6. Without a Vulkan driver the consumer skips its Vulkan checks, saying so, and fails nothing.
execute_process(COMMAND ${CMAKE_COMMAND} -E env VK_DRIVER_FILES=/nonexistent/brume-no-icd.json
                        VK_ICD_FILENAMES=/nonexistent/brume-no-icd.json ${consumer_exe}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 77 OR NOT out MATCHES "SKIPPED: the Vulkan checks need a Vulkan driver")
    message(FATAL_ERROR "install_and_consume: without a Vulkan driver the consumer should skip "
                        "its Vulkan checks (exit 77, SKIPPED); it exited ${rc}:\n${out}${err}")
endif()
message(STATUS "install_and_consume: without a Vulkan driver the consumer skips its Vulkan checks")

if(skipped)
    message(STATUS "install_and_consume: SKIPPED (no GLES or no Vulkan for the embedded shaders)")
    return()
endif()
message(STATUS "install_and_consume: passed")
