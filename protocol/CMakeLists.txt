# The protocol that the host and its clients both speak (docs/protocol.md): kenka.idl, whose C
# types Cyclone's idlc generates into the build as protocol/kenka.h (BASE_DIR keeps the folder,
# so it is included by that name), the DDS helpers, the topics and their QoS, the snapshot codec
# and planner. It depends on the core only, never on server/ or client/.
idlc_generate(TARGET kenka_idl FILES kenka.idl BASE_DIR ${PROJECT_SOURCE_DIR} WARNINGS no-implicit-extensibility)

add_library(kenka_protocol
  dds_util.cpp
  keys.cpp
  secure_mode.cpp
  snapshot_codec.cpp
  snapshot_planner.cpp
  topics.cpp
  wire_auth.cpp
)
# The repository's root is the include root: "protocol/topics.hpp".
target_include_directories(kenka_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kenka_protocol PUBLIC kenka_core kenka_idl CycloneDDS::ddsc PkgConfig::sodium)
# DDS Security's plugins (secure mode): Debian ships them with libddsc0debian in a folder of
# their own, which DDS loads them from by path.
find_library(KENKA_DDS_SECURITY_AUTH dds_security_auth PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian
  NO_DEFAULT_PATH REQUIRED)
get_filename_component(KENKA_DDS_SECURITY_DIR "${KENKA_DDS_SECURITY_AUTH}" DIRECTORY)
target_compile_definitions(kenka_protocol PRIVATE KENKA_DDS_SECURITY_DIR="${KENKA_DDS_SECURITY_DIR}")
