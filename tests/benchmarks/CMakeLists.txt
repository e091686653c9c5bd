find_package(benchmark CONFIG REQUIRED)
# OpenCV is optional: with it, the effect filters are timed against OpenCV's in the same run;
# without it those peers are left out. Debian's -dev packages of core and imgproc ship no
# OpenCVConfig.cmake (libopencv-dev does), so the headers and libraries are also looked up.
find_package(OpenCV QUIET COMPONENTS core imgproc)
if(NOT OpenCV_FOUND)
    find_path(CAPRICCIO_OPENCV_INCLUDE opencv2/imgproc.hpp PATH_SUFFIXES opencv4)
    find_library(CAPRICCIO_OPENCV_CORE opencv_core)
    find_library(CAPRICCIO_OPENCV_IMGPROC opencv_imgproc)
    if(CAPRICCIO_OPENCV_INCLUDE AND CAPRICCIO_OPENCV_CORE AND CAPRICCIO_OPENCV_IMGPROC)
        set(OpenCV_FOUND TRUE)
        set(OpenCV_INCLUDE_DIRS ${CAPRICCIO_OPENCV_INCLUDE})
        set(CAPRICCIO_OPENCV_LIBS ${CAPRICCIO_OPENCV_CORE} ${CAPRICCIO_OPENCV_IMGPROC})
    endif()
else()
    set(CAPRICCIO_OPENCV_LIBS opencv_core opencv_imgproc)
endif()

# One benchmark binary; each file one area (geometry, paint, io...). Built by default so that
# it keeps compiling, run by `make bench`.
file(GLOB CAPRICCIO_BENCHMARKS_SOURCES CONFIGURE_DEPENDS *.cpp)
if(CAPRICCIO_BENCHMARKS_SOURCES)
    add_executable(capriccio_bench ${CAPRICCIO_BENCHMARKS_SOURCES})
    target_include_directories(capriccio_bench PRIVATE ${PROJECT_SOURCE_DIR}/src
                                                       ${PROJECT_SOURCE_DIR}/tests/support)
    target_link_libraries(capriccio_bench PRIVATE capriccio_core capriccio_options
                                                  benchmark::benchmark_main)
    target_link_libraries(capriccio_bench PRIVATE OpenImageIO::OpenImageIO) # document_bench's peer
    if(OpenCV_FOUND)
        target_include_directories(capriccio_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
        target_link_libraries(capriccio_bench PRIVATE ${CAPRICCIO_OPENCV_LIBS})
        target_compile_definitions(capriccio_bench PRIVATE CAPRICCIO_HAVE_OPENCV=1)
    else()
        message(STATUS "OpenCV not found: the benchmarks against OpenCV are skipped")
        target_compile_definitions(capriccio_bench PRIVATE CAPRICCIO_HAVE_OPENCV=0)
    endif()
endif()

# The renderer's benchmark (render_bench.cpp) reads ../shared/data and needs a display.
if(TARGET capriccio_bench)
    target_link_libraries(capriccio_bench PRIVATE capriccio_render)
    target_compile_definitions(capriccio_bench PRIVATE CAPRICCIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
