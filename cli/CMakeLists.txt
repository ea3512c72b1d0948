file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(froth ${cli_sources})
target_link_libraries(froth PRIVATE froth_engine froth_db froth_sweep CLI11::CLI11)
set_target_properties(froth PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# `froth plot` runs the scripts of this source tree's analysis/ (FROTH_ANALYSIS_DIR overrides it).
target_compile_definitions(froth PRIVATE FROTH_ANALYSIS_DIR="${CMAKE_SOURCE_DIR}/analysis")
