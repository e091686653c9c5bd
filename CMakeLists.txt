cmake_minimum_required(VERSION 3.25)
project(capriccio VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CAPRICCIO_WERROR "Treat warnings as errors (CI)" OFF)
option(CAPRICCIO_TESTS "Build the test suite" ON)
option(CAPRICCIO_SANITIZE "AddressSanitizer + UndefinedBehaviorSanitizer build (preset asan)" OFF)
option(CAPRICCIO_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; preset fuzz)" OFF)

# Every target of the sanitizer build is instrumented; a report stops the test that made it.
# With CAPRICCIO_FUZZ the code also carries libFuzzer's coverage counters (the sanitizer runtime
# gives them a default home), so one clang build runs both the suite and the fuzz targets.
if(CAPRICCIO_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                        -fno-omit-frame-pointer)
    add_link_options(-fsanitize=address,undefined)
    # Mesa's software driver is opened with dlopen and closed at exit, so LeakSanitizer, which
    # reports after that, cannot name the library of the two blocks it keeps and lsan.supp
    # cannot suppress them. Preloaded for the tests that open OpenGL, it stays mapped.
    find_file(CAPRICCIO_MESA_GLX libGLX_mesa.so.0 PATHS /usr/lib/x86_64-linux-gnu)
    find_file(CAPRICCIO_MESA_DRI swrast_dri.so PATHS /usr/lib/x86_64-linux-gnu/dri)
    if(CAPRICCIO_MESA_GLX AND CAPRICCIO_MESA_DRI)
        set(CAPRICCIO_GL_TEST_ENVIRONMENT "LD_PRELOAD=${CAPRICCIO_MESA_GLX}:${CAPRICCIO_MESA_DRI}")
    endif()
endif()
if(CAPRICCIO_FUZZ)
    add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# -fno-math-errno lets per-pixel loops vectorise (see ARCHITECTURE.md, "Kernels the compiler
# can vectorise"); GCC's -O2 cost model ("very cheap") refuses row loops of unknown length, so
# the dynamic model is asked for everywhere (GCC only: clang has no such flag). Measured on the
# paint kernels: a locked dab went from 44 to 15 us. The shipped binary keeps the x86-64 baseline (no -march);
# its hot loops carry AVX2 and AVX-512 copies chosen at load time (src/core/simd_clones.h), and
# -ffp-contract=off keeps those copies from fusing multiplies and adds, so all give the same bytes.
# Designated initialisers that leave members at their defaults are the style (effect and
# parameter declarations), so -Wextra's missing-field-initializers is turned off.
add_library(capriccio_options INTERFACE)
target_compile_options(capriccio_options INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wno-missing-field-initializers -fno-math-errno -ffp-contract=off
    -ftree-vectorize $<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>
    $<$<BOOL:${CAPRICCIO_WERROR}>:-Werror>)
target_compile_definitions(capriccio_options INTERFACE CAPRICCIO_VERSION="${PROJECT_VERSION}")

find_package(OpenImageIO CONFIG REQUIRED)
# Debian 12's OpenImageIO config names /usr/include/opencv4 although OIIO needs no OpenCV headers;
# drop include folders that do not exist rather than install OpenCV.
get_target_property(_oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _oiio_includes EXCLUDE REGEX "opencv4")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_oiio_includes}")
find_package(OpenEXR CONFIG REQUIRED)
find_package(Imath CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED) # zip containers: documents, OpenRaster

# libcapriccio: the core, io, sample, geometry, paint, effect and document modules. Never includes OpenGL, GLFW or ImGui.
file(GLOB CAPRICCIO_CORE_SOURCES CONFIGURE_DEPENDS
    src/core/*.cpp src/geometry/*.cpp src/io/*.cpp src/samples/*.cpp src/paint/*.cpp src/effects/*.cpp
    src/document/*.cpp src/model/*.cpp)
add_library(capriccio_core STATIC ${CAPRICCIO_CORE_SOURCES})
target_include_directories(capriccio_core PUBLIC include PRIVATE src)
target_link_libraries(capriccio_core
    PUBLIC glm::glm Threads::Threads
    PRIVATE capriccio_options OpenImageIO::OpenImageIO OpenEXR::OpenEXR Imath::Imath
            nlohmann_json::nlohmann_json fmt::fmt ZLIB::ZLIB)
target_compile_definitions(capriccio_core PUBLIC GLM_FORCE_XYZW_ONLY)
# The texture sampler's taps are loads at computed indices: GCC 12's tuning builds a vector of
# them from scalar loads; the AVX2 and AVX-512 copies are asked to use the gather instructions.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    set_source_files_properties(src/effects/texture.cpp PROPERTIES COMPILE_OPTIONS -mtune-ctrl=use_gather)
endif()
# The geometry's pixel kernels select between values that may be NaN or a division by zero; without
# trapping maths GCC may compute both sides and vectorise them (results are unchanged).
set_source_files_properties(src/geometry/derive_pixels.cpp src/geometry/derive_geometry.cpp
                            PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
# Where the shipped data (samples/cutouts) is found when $CAPRICCIO_DATA_DIR is not set.
target_compile_definitions(capriccio_core PRIVATE CAPRICCIO_DATA_DIR="${PROJECT_SOURCE_DIR}")

# Pen tablets: HID report descriptors, pen reports, vendor protocols, and the libusb device layer.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAPRICCIO_LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
file(GLOB CAPRICCIO_TABLET_SOURCES CONFIGURE_DEPENDS src/tablet/*.cpp)
add_library(capriccio_tablet STATIC ${CAPRICCIO_TABLET_SOURCES})
target_include_directories(capriccio_tablet PUBLIC include PRIVATE src)
target_link_libraries(capriccio_tablet PUBLIC capriccio_core Threads::Threads
                                       PRIVATE capriccio_options PkgConfig::CAPRICCIO_LIBUSB fmt::fmt
                                               nlohmann_json::nlohmann_json)

# The command-line tool.
file(GLOB CAPRICCIO_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(capriccio ${CAPRICCIO_CLI_SOURCES})
target_link_libraries(capriccio PRIVATE capriccio_core capriccio_options CLI11::CLI11 fmt::fmt
                                        nlohmann_json::nlohmann_json)
include(cmake/render.cmake)
target_link_libraries(capriccio PRIVATE capriccio_tablet)

if(CAPRICCIO_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
include(cmake/app.cmake)
if(CAPRICCIO_FUZZ)
    add_subdirectory(tests/fuzz)
endif()
