# Modules point one way (README.md, "Layout"): each module's targets may link only brume
# targets of the modules below it. brume_check_layers() reads the link libraries of every
# module target that this build defines and stops the configuration naming the first target
# that links a module it must not use. tests/test_layers.cpp checks the same rule on the
# sources (#include lines) and on the CMakeLists.txt files.
include_guard(GLOBAL)

# Module of each of our targets, and the modules each module may use.
set(BRUME_LAYER_include brume)
set(BRUME_LAYER_io brume_io)
set(BRUME_LAYER_runtime brume_runtime)
set(BRUME_LAYER_codegen brume_codegen brume_codegen_glslang)
set(BRUME_LAYER_conformance brume_conformance)
set(BRUME_LAYER_render brume_render)
set(BRUME_LAYER_scene brume_scene)
set(BRUME_LAYER_tools brume_cli brume-gpu-info brume-scenes brume-bake-noise)

set(BRUME_USES_include "")
set(BRUME_USES_io "")
set(BRUME_USES_runtime "")
set(BRUME_USES_codegen include)
set(BRUME_USES_conformance include io runtime codegen)
set(BRUME_USES_render include io runtime codegen)
set(BRUME_USES_scene include io)
set(BRUME_USES_tools include io runtime codegen conformance render scene)

set(BRUME_LAYERS include io runtime codegen conformance render scene tools)

# The module of a library name as written in target_link_libraries (aliases included), or "".
function(brume_layer_of name out)
    string(REGEX REPLACE "^brume::(brume|io|runtime|conformance|scene)$" "brume_\\1" name "${name}")
    if(name STREQUAL "brume_brume")
        set(name brume)
    endif()
    foreach(layer IN LISTS BRUME_LAYERS)
        if(name IN_LIST BRUME_LAYER_${layer})
            set(${out} ${layer} PARENT_SCOPE)
            return()
        endif()
    endforeach()
    set(${out} "" PARENT_SCOPE)
endfunction()

function(brume_check_layers)
    foreach(layer IN LISTS BRUME_LAYERS)
        foreach(target IN LISTS BRUME_LAYER_${layer})
            if(NOT TARGET ${target})
                continue()
            endif()
            get_target_property(type ${target} TYPE)
            set(links "")
            if(NOT type STREQUAL "INTERFACE_LIBRARY")
                get_target_property(links ${target} LINK_LIBRARIES)
            endif()
            get_target_property(interface_links ${target} INTERFACE_LINK_LIBRARIES)
            foreach(link IN LISTS links interface_links)
                # $<LINK_ONLY:x> (a static library's private dependency) names x.
                string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
                brume_layer_of("${link}" used)
                if(used STREQUAL "" OR used STREQUAL layer)
                    continue()
                endif()
                if(NOT used IN_LIST BRUME_USES_${layer})
                    message(FATAL_ERROR
                        "brume: ${target} (${layer}/) links ${link} (${used}/), but ${layer}/ "
                        "may use only: ${BRUME_USES_${layer}} (see cmake/BrumeLayers.cmake)")
                endif()
            endforeach()
        endforeach()
    endforeach()
endfunction()
