find_package(benchmark CONFIG REQUIRED)

# One benchmark binary; each file one area (geometry, paint, io...). Built by default so that
# it keeps compiling, run by `make bench`.
file(GLOB CAPRICCIO_BENCHMARKS_SOURCES CONFIGURE_DEPENDS *.cpp)
if(CAPRICCIO_BENCHMARKS_SOURCES)
    add_executable(capriccio_bench ${CAPRICCIO_BENCHMARKS_SOURCES})
    target_include_directories(capriccio_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(capriccio_bench PRIVATE capriccio_core capriccio_options
                                                  benchmark::benchmark_main)
endif()
