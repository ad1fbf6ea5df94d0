# Results and ratings (issue #36): finished matches written to a store (SQLite, embedded) in
# one transaction with their players' Glicko-2 ratings, and a spool for what waits for it.
find_package(SQLite3 REQUIRED)
add_library(kenka_results
  glicko2.cpp
  match_result.cpp
  result_store.cpp
  result_spool.cpp
  sqlite_store.cpp
)
target_include_directories(kenka_results PUBLIC ${PROJECT_SOURCE_DIR})  # "results/glicko2.hpp"
target_link_libraries(kenka_results PUBLIC nlohmann_json::nlohmann_json PRIVATE SQLite::SQLite3)
