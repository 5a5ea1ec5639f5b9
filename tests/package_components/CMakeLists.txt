# The installed package's components (run by cmake/InstallAndConsume.cmake against its prefix):
#   CASE=header_only  find_package(brume) with the generator's dependencies hidden still gives
#                     brume::brume, brume::brume-cli and brume_add_shaders, and no brume::codegen;
#   CASE=codegen      find_package(brume COMPONENTS codegen) with glslang hidden fails, naming it.
cmake_minimum_required(VERSION 3.25)
project(brume_package_components LANGUAGES CXX)

if(CASE STREQUAL "header_only")
    find_package(brume CONFIG REQUIRED)
    if(NOT TARGET brume::brume OR NOT TARGET brume::brume-cli OR TARGET brume::codegen
       OR NOT COMMAND brume_add_shaders)
        message(FATAL_ERROR "header-only package: expected brume::brume, brume::brume-cli and "
                            "brume_add_shaders without brume::codegen")
    endif()
    message(STATUS "package_components: header_only ok")
elseif(CASE STREQUAL "codegen")
    find_package(brume CONFIG REQUIRED COMPONENTS codegen)
else()
    message(FATAL_ERROR "unknown CASE '${CASE}'")
endif()
