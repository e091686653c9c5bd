find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Unit tests: one binary for the whole suite, each test file one concept.
file(GLOB CAPRICCIO_UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp)
add_executable(capriccio_tests ${CAPRICCIO_UNIT_TESTS})
target_include_directories(capriccio_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(capriccio_tests PRIVATE capriccio_core capriccio_options GTest::gtest_main
                                              OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
target_compile_definitions(capriccio_tests PRIVATE
    CAPRICCIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CAPRICCIO_CLI="$<TARGET_FILE:capriccio>")
add_dependencies(capriccio_tests capriccio)
gtest_discover_tests(capriccio_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Formatting is part of the suite, as STYLE.md asks of CI.
add_test(NAME format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(format PROPERTIES LABELS lint)

add_subdirectory(benchmarks)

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
