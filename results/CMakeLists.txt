# Results and ratings (issue #36): finished matches written to a store (SQLite embedded, or a
# shared PostgreSQL) in one transaction with their players' Glicko-2 ratings, and a spool for what waits for it.
# PostgreSQL through libpq for a store that many hosts share (libpq-dev; CMake's FindPostgreSQL
# wants the server's headers too, which a client does not need: libpq is found by its header).
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
add_library(kenka_results
  glicko2.cpp
  match_result.cpp
  result_store.cpp
  result_spool.cpp
  sql_store.cpp
  sqlite_store.cpp
  postgres_store.cpp
)
target_include_directories(kenka_results PUBLIC ${PROJECT_SOURCE_DIR})  # "results/glicko2.hpp"
target_link_libraries(kenka_results PUBLIC nlohmann_json::nlohmann_json PRIVATE SQLite::SQLite3 PkgConfig::LIBPQ)
