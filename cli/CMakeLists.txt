file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(froth ${cli_sources})
target_link_libraries(froth PRIVATE froth_engine froth_db froth_sweep CLI11::CLI11)
set_target_properties(froth PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
