# The results database: the only code that writes SQL.
file(GLOB_RECURSE db_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(froth_db STATIC ${db_sources})
target_link_libraries(froth_db PUBLIC froth_options SQLite::SQLite3 nlohmann_json::nlohmann_json)
