# The campaign driver: expansion, dispatch to `froth run` workers, ingest into the db layer.
file(GLOB_RECURSE sweep_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(froth_sweep STATIC ${sweep_sources})
target_link_libraries(froth_sweep PUBLIC froth_options froth_engine froth_db)
