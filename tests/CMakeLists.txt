find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Unit tests: one binary for the whole suite, each test file one concept.
file(GLOB CAPRICCIO_UNIT_TESTS CONFIGURE_DEPENDS unit/*.cpp)
# The fuzz targets' entry functions, so that tests/fuzz/regressions is replayed by the unit tests.
add_executable(capriccio_tests ${CAPRICCIO_UNIT_TESTS} fuzz/fuzz_entries.cpp)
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

# The sanitizer build leaves the benchmarks out: ctest does not run them, and they take long to build.
if(NOT CAPRICCIO_SANITIZE)
    add_subdirectory(benchmarks)
endif()
