# brume_scene: scene files, the JSON form of brume::scene (include/brume/scene.hpp) and its
# density grid files (raw, NRRD). Beside render/: it uses include/ only, and only tools/ may
# use it. Added by the root CMakeLists.txt. See docs/scenes.md.
#
# Targets:
#   brume_scene        load_scene, parse_scene, read_raw_grid, read_nrrd_grid
#                      (brume/scene_io/load.hpp)
#   brume_scene_tests  tests/scene/test_*.cpp (doctest), CTest prefix "scene/"

find_package(nlohmann_json 3 CONFIG REQUIRED)  # Debian: nlohmann-json3-dev

add_library(brume_scene STATIC src/load.cpp src/grid_file.cpp)
add_library(brume::scene ALIAS brume_scene)
target_include_directories(brume_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brume_scene PUBLIC brume::brume PRIVATE nlohmann_json::nlohmann_json brume_warnings)

if(BRUME_BUILD_TESTS)
    file(GLOB scene_test_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/scene/test_*.cpp)
    list(SORT scene_test_sources)
    add_executable(brume_scene_tests ${scene_test_sources})
    # The default cloud (render/include/brume/render/scene.hpp, header-only) is what
    # examples/scenes/cloud.json must equal; the test reads that header, not brume_render.
    target_include_directories(brume_scene_tests PRIVATE ${PROJECT_SOURCE_DIR}/render/include)
    target_link_libraries(brume_scene_tests PRIVATE brume_scene brume_doctest_main brume_warnings)
    target_compile_definitions(brume_scene_tests PRIVATE
        BRUME_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        BRUME_SCENE_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/test-output")
    brume_discover_tests(brume_scene_tests PREFIX "scene/")
endif()
