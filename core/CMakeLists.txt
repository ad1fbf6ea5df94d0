add_library(kenka_core
  src/aero_table.cpp
  src/apply_inputs.cpp
  src/arena.cpp
  src/bend_spars.cpp
  src/chain.cpp
  src/chain_drag.cpp
  src/chain_springs.cpp
  src/cut_lines.cpp
  src/fast_projection.cpp
  src/finish_substep.cpp
  src/flier_finite.cpp
  src/ground_players.cpp
  src/ground_contact.cpp
  src/integrate.cpp
  src/kite_aerodynamics.cpp
  src/height_map.cpp
  src/kite_design.cpp
  src/kite_model.cpp
  src/line_contacts.cpp
  src/line_material.cpp
  src/match.cpp
  src/bots.cpp
  src/reel.cpp
  src/replay.cpp
  src/rules.cpp
  src/scenario.cpp
  src/spar_bending.cpp
  src/stage_profile.cpp
  src/state_hash.cpp
  src/step.cpp
  src/tension_predictor.cpp
  src/text_file.cpp
  src/tridiagonal.cpp
  src/wind.cpp
  src/wide_kernels.cpp
  src/wind_advection.cpp
  src/wind_boundary.cpp
  src/wind_grid.cpp
  src/wind_projection.cpp
  src/wind_multigrid.cpp
  src/wind_viscosity.cpp
  src/parallel_chunks.cpp
)
target_include_directories(kenka_core PUBLIC include PRIVATE src)
target_link_libraries(kenka_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE fcl box2d::box2d)
target_compile_definitions(kenka_core PRIVATE KENKA_ASSET_DIR="${KENKA_ASSET_DIR}")
set_source_files_properties(src/replay.cpp PROPERTIES COMPILE_DEFINITIONS "KENKA_BUILD_ID=\"${KENKA_BUILD_ID}\"")
