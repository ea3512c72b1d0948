# The engine: one simulation from a resolved case. Knows nothing of campaigns, SQLite or processes.
file(GLOB_RECURSE engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(froth_engine STATIC ${engine_sources})
add_dependencies(froth_engine froth_version_header)
target_link_libraries(froth_engine PUBLIC froth_options Eigen3::Eigen nlohmann_json::nlohmann_json
                      ${HDF5_C_LIBRARIES} Threads::Threads)
target_include_directories(froth_engine SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(froth_engine PUBLIC ${HDF5_C_DEFINITIONS})
# The solver kernels' second build; chosen at run time only on CPUs with AVX2 (block_kernels.cpp).
# No -mfma: fused multiply-adds would round differently from the baseline build. -fno-math-errno lets
# square roots vectorise (their arguments are positive; errno is never read).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dynamics/block_kernels_baseline.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# Elsewhere than x86-64 the second build is a copy of the baseline that is never chosen.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dynamics/block_kernels_avx2.cpp
                              PROPERTIES COMPILE_OPTIONS "-mavx2;-fno-math-errno")
else()
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dynamics/block_kernels_avx2.cpp
                              PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
endif()
