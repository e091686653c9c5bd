# libFuzzer targets, one binary per *_fuzz.cpp (each defines LLVMFuzzerTestOneInput). Built with
# clang by `cmake --preset fuzz` (CAPRICCIO_FUZZ=ON), run by `make fuzz` (scripts/fuzz.sh).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CAPRICCIO_FUZZ needs clang (libFuzzer): use `cmake --preset fuzz`")
endif()

# The entry functions the unit tests also replay (tests/unit/fuzz_regression_test.cpp).
add_library(capriccio_fuzz_entries STATIC fuzz_entries.cpp)
target_include_directories(capriccio_fuzz_entries PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(capriccio_fuzz_entries PUBLIC capriccio_core capriccio_render
                                             PRIVATE capriccio_options OpenImageIO::OpenImageIO)
target_compile_definitions(capriccio_fuzz_entries PRIVATE
    CAPRICCIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}") # the model seed: samples/models/interior.obj

file(GLOB CAPRICCIO_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
set(CAPRICCIO_FUZZERS "")
foreach(_source IN LISTS CAPRICCIO_FUZZ_TARGETS)
    get_filename_component(_name ${_source} NAME_WE)
    add_executable(${_name} ${_source})
    target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(${_name} PRIVATE capriccio_fuzz_entries capriccio_core capriccio_tablet
                                           capriccio_options)
    target_link_options(${_name} PRIVATE -fsanitize=fuzzer)
    list(APPEND CAPRICCIO_FUZZERS ${_name})
endforeach()

# Writes the seeds of every target (scripts/fuzz.sh runs it once per corpus).
add_executable(capriccio_fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(capriccio_fuzz_seeds PRIVATE capriccio_fuzz_entries capriccio_options)
add_custom_target(fuzzers DEPENDS ${CAPRICCIO_FUZZERS} capriccio_fuzz_seeds)
