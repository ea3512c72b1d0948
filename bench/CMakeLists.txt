# Google Benchmark micro-suite of the hot kernels (issue 7): bench/micro/run.sh builds and runs it.
find_package(benchmark REQUIRED)

file(GLOB FROTH_MICRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/micro/*.cpp)
add_executable(froth_micro ${FROTH_MICRO_SOURCES})
target_link_libraries(froth_micro PRIVATE froth_engine froth_options benchmark::benchmark)
