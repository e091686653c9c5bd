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
target_link_libraries(capriccio_tests PRIVATE capriccio_tablet)
gtest_discover_tests(capriccio_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Formatting is part of the suite, as STYLE.md asks of CI.
add_test(NAME format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(format PROPERTIES LABELS lint)

add_subdirectory(benchmarks)
