# A project outside brume's build that uses an installed brume, as a user's project would: the
# header-only kernels, and shaders generated at its build time by brume_add_shaders from an
# example scene file and from its own kernels (ring_media.hpp), run on GLES and on Vulkan in
# main.cpp (its own EGL + GLES 3 and Vulkan compute code: brume's runtime is not installed).
cmake_minimum_required(VERSION 3.25)
project(brume_consumer LANGUAGES CXX)

find_package(brume 0.1 CONFIG REQUIRED COMPONENTS codegen)
message(STATUS "brume_consumer: using brume ${brume_VERSION} from ${brume_DIR}")

find_package(PkgConfig REQUIRED)
pkg_check_modules(CONSUMER_GLES REQUIRED IMPORTED_TARGET egl glesv2)
find_package(Vulkan REQUIRED)  # Debian: libvulkan-dev; the driver (lavapipe) only at run time

# The example scene is brume's (a real project names its own); the install_and_consume test
# gives a copy, which it touches to see the shaders regenerate.
set(BRUME_CONSUMER_SCENE ${CMAKE_CURRENT_SOURCE_DIR}/../../examples/scenes/noise.json
    CACHE FILEPATH "The scene file whose shaders the consumer embeds")
set(scene ${BRUME_CONSUMER_SCENE})

add_executable(brume_consumer main.cpp)
target_compile_features(brume_consumer PRIVATE cxx_std_20)
target_compile_options(brume_consumer PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(brume_consumer PRIVATE brume::brume PkgConfig::CONSUMER_GLES Vulkan::Vulkan)
target_include_directories(brume_consumer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# consumer_shaders.hpp: noise.frag / .spv from the scene file, ring_pixel.frag / .spv and the
# snippet set consumer_kernels.glsl / .spv from ring_media.hpp (its density defines
# brume_density; ring_pixel is a whole pixel entry).
brume_add_shaders(TARGET brume_consumer
    SCENES ${scene}
    KERNELS ring_media.hpp march_density_box
    ENTRIES ring_pixel
    NAMESPACE consumer_shaders
    HEADER consumer_shaders.hpp
    SET_NAME consumer_kernels)

# brume's own native render of the scene, which main.cpp compares the embedded shader with.
set(native_pfm ${CMAKE_CURRENT_BINARY_DIR}/noise_native.pfm)
add_custom_command(OUTPUT ${native_pfm}
    COMMAND brume::brume-cli render ${scene} --backend native -o ${native_pfm}
    DEPENDS ${scene} $<TARGET_FILE:brume::brume-cli>
    COMMENT "brume render: the example scene natively"
    VERBATIM)
target_sources(brume_consumer PRIVATE ${native_pfm})
set_source_files_properties(${native_pfm} PROPERTIES HEADER_FILE_ONLY TRUE)
target_compile_definitions(brume_consumer PRIVATE CONSUMER_SCENE_NATIVE_PFM="${native_pfm}")
