# brume_scene: scene files, the JSON form of brume::scene (include/brume/scene.hpp) and its
# density grid files (raw, NRRD, OpenVDB). Beside render/: it uses include/ only, and only
# tools/ may use it. Added by the root CMakeLists.txt. See docs/scenes.md.
#
# Targets:
#   brume_scene        load_scene, parse_scene, read_raw_grid, read_nrrd_grid, read_vdb_grid
#                      (brume/scene_io/load.hpp)
#   brume_scene_tests  tests/scene/test_*.cpp (doctest), CTest prefix "scene/"
#   brume-make-vdb     the OpenVDB files of the tests and examples/scenes/smoke.vdb
#                      (tests/scene/brume_make_vdb.cpp; with the tests and OpenVDB)

find_package(nlohmann_json 3 CONFIG REQUIRED)  # Debian: nlohmann-json3-dev

# OpenVDB (Debian: libopenvdb-dev, plus libboost-iostreams-dev for the Boost headers that
# OpenVDB's headers include and its FindOpenVDB.cmake requires). Debian ships a find module,
# not a package config, in lib/<arch>/cmake/OpenVDB. BRUME_OPENVDB=AUTO uses OpenVDB when both
# are found, ON requires them, OFF builds without: a .vdb grid is then refused by a message
# naming the package.
set(BRUME_OPENVDB AUTO CACHE STRING "Read OpenVDB (.vdb) grids: AUTO, ON or OFF")
set_property(CACHE BRUME_OPENVDB PROPERTY STRINGS AUTO ON OFF)
set(BRUME_HAVE_OPENVDB OFF)
if(NOT BRUME_OPENVDB STREQUAL "OFF")
    set(module_dirs "")
    foreach(prefix IN LISTS CMAKE_PREFIX_PATH CMAKE_SYSTEM_PREFIX_PATH)
        list(APPEND module_dirs ${prefix}/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB
                                ${prefix}/lib/cmake/OpenVDB)
    endforeach()
    find_path(BRUME_OPENVDB_MODULE_DIR FindOpenVDB.cmake PATHS ${module_dirs} NO_DEFAULT_PATH)
    # FindOpenVDB.cmake stops the configuration when Boost is missing: look first.
    find_package(Boost QUIET COMPONENTS iostreams)
    if(BRUME_OPENVDB_MODULE_DIR AND Boost_FOUND)
        list(APPEND CMAKE_MODULE_PATH ${BRUME_OPENVDB_MODULE_DIR})
        find_package(OpenVDB REQUIRED)
        set(BRUME_HAVE_OPENVDB ON)
    elseif(BRUME_OPENVDB STREQUAL "ON")
        message(FATAL_ERROR "brume: BRUME_OPENVDB=ON, but OpenVDB was not found; install "
                            "Debian's libopenvdb-dev and libboost-iostreams-dev (scripts/install-deps)")
    else()
        message(WARNING "brume: OpenVDB not found (Debian: libopenvdb-dev, libboost-iostreams-dev; "
                        "scripts/install-deps): building without .vdb grids")
    endif()
endif()

add_library(brume_scene STATIC src/load.cpp src/write.cpp src/schema_doc.cpp src/grid_file.cpp src/vdb_file.cpp src/input_limits.cpp)
add_library(brume::scene ALIAS brume_scene)
target_include_directories(brume_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brume_scene PUBLIC brume::brume PRIVATE nlohmann_json::nlohmann_json brume_warnings)
if(BRUME_HAVE_OPENVDB)
    # Only src/vdb_file.cpp includes OpenVDB's headers; users of brume_scene link OpenVDB
    # but compile without it (a private dependency of a static library).
    set_source_files_properties(src/vdb_file.cpp PROPERTIES COMPILE_DEFINITIONS BRUME_HAVE_OPENVDB=1)
    target_link_libraries(brume_scene PRIVATE OpenVDB::openvdb)
endif()

if(BRUME_BUILD_TESTS)
    file(GLOB scene_test_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/scene/test_*.cpp)
    list(SORT scene_test_sources)
    add_executable(brume_scene_tests ${scene_test_sources})
    # test_fuzz_regressions.cpp replays the fuzz targets' bodies (fuzz/fuzz_targets.hpp).
    target_include_directories(brume_scene_tests PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
    # test_examples.cpp holds docs/scenes.md's benchmark block to the benchmark's form
    # (benchmarks/scene_benchmark_table.hpp).
    target_include_directories(brume_scene_tests PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks)
    target_link_libraries(brume_scene_tests PRIVATE brume_scene brume_doctest_main brume_warnings)
    target_compile_definitions(brume_scene_tests PRIVATE
        BRUME_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        BRUME_SCENE_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/test-output")
    if(BRUME_HAVE_OPENVDB)
        # The tests' .vdb files are written at build time by the tool, into vdb/; the test
        # holds examples/scenes/smoke.vdb to the tool's smoke of today.
        add_executable(brume-make-vdb ${PROJECT_SOURCE_DIR}/tests/scene/brume_make_vdb.cpp)
        target_link_libraries(brume-make-vdb PRIVATE OpenVDB::openvdb brume_warnings)
        set(vdb_dir ${CMAKE_CURRENT_BINARY_DIR}/vdb)
        set(vdb_files "")
        foreach(name smoke several with_density one_float no_float empty huge level_set tiny)
            list(APPEND vdb_files ${vdb_dir}/${name}.vdb)
        endforeach()
        add_custom_command(OUTPUT ${vdb_files}
            COMMAND brume-make-vdb ${vdb_dir}
            DEPENDS brume-make-vdb
            COMMENT "Writing the OpenVDB test grids")
        add_custom_target(brume_scene_vdb_files DEPENDS ${vdb_files})
        add_dependencies(brume_scene_tests brume_scene_vdb_files)
        target_compile_definitions(brume_scene_tests PRIVATE
            BRUME_HAVE_OPENVDB=1 BRUME_SCENE_VDB_DIR="${vdb_dir}")
    endif()
    brume_discover_tests(brume_scene_tests PREFIX "scene/" LABELS_FROM_SUITES)
endif()
