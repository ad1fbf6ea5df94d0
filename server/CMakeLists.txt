# The match host: its input gate, its send pacer, its slot table, its publisher, its report and
# the host itself, over the protocol.
add_library(kenka_server
  input_gate.cpp
  send_pacer.cpp
  player_name.cpp
  kite_offers.cpp
  slot_table.cpp
  publisher.cpp
  host_report.cpp
  match_host.cpp
  match_offer.cpp
  rotation.cpp
  match_registry.cpp
)
target_include_directories(kenka_server PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kenka_server PUBLIC kenka_protocol kenka_results nlohmann_json::nlohmann_json)
