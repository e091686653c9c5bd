find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Unit tests: one binary for the whole suite, each test file one concept.
file(GLOB CAPRICCIO_UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp)
# The fuzz targets' entry functions, so that tests/fuzz/regressions is replayed by the unit tests.
add_executable(capriccio_tests ${CAPRICCIO_UNIT_TESTS} fuzz/fuzz_entries.cpp)
target_include_directories(capriccio_tests PRIVATE ${PROJECT_SOURCE_DIR}/src
                                                  ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(capriccio_tests PRIVATE capriccio_core capriccio_options GTest::gtest_main
                                              OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
target_compile_definitions(capriccio_tests PRIVATE
    CAPRICCIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CAPRICCIO_CLI="$<TARGET_FILE:capriccio>")
add_dependencies(capriccio_tests capriccio)
target_link_libraries(capriccio_tests PRIVATE capriccio_tablet)
# The sanitizer pass runs the binary in two processes (a shard for each core) rather than one per
# test: under AddressSanitizer a process costs seconds to start and to set up its sample scenes,
# and one per test made the pass last most of an hour.
if(CAPRICCIO_SANITIZE)
    foreach(shard 0 1)
        add_test(NAME unit.${shard} COMMAND capriccio_tests --gtest_brief=1)
        set_tests_properties(unit.${shard} PROPERTIES LABELS unit TIMEOUT 3600
            ENVIRONMENT "GTEST_TOTAL_SHARDS=2;GTEST_SHARD_INDEX=${shard};${CAPRICCIO_GL_TEST_ENVIRONMENT}")
    endforeach()
else()
    gtest_discover_tests(capriccio_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()

# The renderer's tests (render_*_test.cpp) need OpenGL: without a display they skip with a
# message, so the suite also runs them under Xvfb with Mesa's software renderer (with-xvfb.sh:
# the server picks its own display number, so it never races another suite's for one).
target_link_libraries(capriccio_tests PRIVATE capriccio_render)
add_test(NAME render.xvfb
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/with-xvfb.sh --screen 640x480x24
                 $<TARGET_FILE:capriccio_tests> --gtest_filter=Render* --gtest_brief=1
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# The project's own models rendered as `make run` uses them (scripts/render-samples.sh).
add_test(NAME render.samples
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/render-samples.sh ${PROJECT_BINARY_DIR})
set_tests_properties(render.xvfb render.samples PROPERTIES
    LABELS gui RESOURCE_LOCK xvfb TIMEOUT 600)
if(CAPRICCIO_GL_TEST_ENVIRONMENT) # the sanitizer build (CMakeLists.txt says why)
    set_tests_properties(render.xvfb render.samples PROPERTIES
        ENVIRONMENT "${CAPRICCIO_GL_TEST_ENVIRONMENT}" TIMEOUT 1800)
endif()

# Formatting is part of the suite, as STYLE.md asks of CI (once: not again in the sanitizer pass).
if(NOT CAPRICCIO_SANITIZE)
    add_test(NAME format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
    set_tests_properties(format PROPERTIES LABELS lint)
endif()

# The sanitizer build leaves the benchmarks out: ctest does not run them, and they take long to build.
if(NOT CAPRICCIO_SANITIZE)
    add_subdirectory(benchmarks)
endif()

# The Blender add-on's export tests (tests/unit/blender_export_test.cpp) use this Blender, or
# $CAPRICCIO_BLENDER, or `blender` on PATH; they skip with a message when there is none.
find_program(CAPRICCIO_BLENDER_EXECUTABLE blender)
# (On that one file, so the other tests' compile lines, and their ccache entries, stay the same.)
if(NOT CAPRICCIO_BLENDER_EXECUTABLE)
    set(CAPRICCIO_BLENDER_FOUND "")
else()
    set(CAPRICCIO_BLENDER_FOUND "${CAPRICCIO_BLENDER_EXECUTABLE}")
endif()
set_source_files_properties(unit/blender_export_test.cpp PROPERTIES
    COMPILE_DEFINITIONS "CAPRICCIO_BLENDER_EXECUTABLE=\"${CAPRICCIO_BLENDER_FOUND}\"")
