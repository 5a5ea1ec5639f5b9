# brume_io: writing output files. The bottom layer under codegen/, render/, conformance/ and
# tools/: it depends on nothing of ours. Added by the root CMakeLists.txt.
#
# Targets:
#   brume_io        write_file (brume/io/file.hpp)
#   brume_io_tests  tests/io/test_*.cpp (doctest), CTest prefix "io/"

add_library(brume_io STATIC src/file.cpp)
add_library(brume::io ALIAS brume_io)
target_compile_features(brume_io PUBLIC cxx_std_20)
target_include_directories(brume_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(brume_io PRIVATE brume_warnings)

if(BRUME_BUILD_TESTS)
    file(GLOB io_test_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/io/test_*.cpp)
    list(SORT io_test_sources)
    add_executable(brume_io_tests ${io_test_sources})
    target_link_libraries(brume_io_tests PRIVATE brume_io brume_doctest_main brume_warnings)
    brume_discover_tests(brume_io_tests PREFIX "io/")
endif()
