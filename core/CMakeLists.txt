add_library(kenka_core
  src/contact/broadphase.cpp
  src/contact/hooks.cpp
  src/contact/joint_projection.cpp
  src/contact/kite_contacts.cpp
  src/contact/line_contacts.cpp
  src/contact/line_crossing.cpp
  src/contact/line_on_line.cpp
  src/fight/cut_lines.cpp
  src/fight/ground_players.cpp
  src/fight/rules.cpp
  src/fight/wear_record.cpp
  src/flier/aero_table.cpp
  src/flier/bend_spars.cpp
  src/flier/chain.cpp
  src/flier/chain_drag.cpp
  src/flier/chain_springs.cpp
  src/flier/fast_projection.cpp
  src/flier/flier_finite.cpp
  src/flier/ground_contact.cpp
  src/flier/hand_feel.cpp
  src/flier/integrate.cpp
  src/flier/kite_aerodynamics.cpp
  src/flier/kite_model.cpp
  src/flier/line_material.cpp
  src/flier/reel.cpp
  src/flier/spar_bending.cpp
  src/flier/tension_predictor.cpp
  src/flier/tridiagonal.cpp
  src/io/arena.cpp
  src/io/binary_codec.cpp
  src/io/height_map.cpp
  src/io/keyframe_planes.cpp
  src/io/kite_design.cpp
  src/io/match_config_text.cpp
  src/io/output_file.cpp
  src/io/regular_file.cpp
  src/io/replay.cpp
  src/io/replay_reader.cpp
  src/io/state_codec.cpp
  src/io/text_file.cpp
  src/io/zstd_frame.cpp
  src/match/bots.cpp
  src/match/design_rules.cpp
  src/match/match.cpp
  src/match/replay_play.cpp
  src/match/scenario.cpp
  src/platform/parallel_chunks.cpp
  src/platform/wide_kernels.cpp
  src/step/advance_wind.cpp
  src/step/apply_inputs.cpp
  src/step/finish_substep.cpp
  src/step/retry.cpp
  src/step/retry_islands.cpp
  src/step/state_check.cpp
  src/step/state_hash.cpp
  src/step/step.cpp
  src/step/step_workspace.cpp
  src/wind/wind_advection.cpp
  src/wind/wind_at.cpp
  src/wind/wind_boundary.cpp
  src/wind/wind_grid.cpp
  src/wind/wind_multigrid.cpp
  src/wind/wind_projection.cpp
  src/wind/wind_viscosity.cpp
)
target_include_directories(kenka_core PUBLIC include PRIVATE src)
target_link_libraries(kenka_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE fcl box2d::box2d zstd::libzstd_shared)
target_compile_definitions(kenka_core PRIVATE KENKA_ASSET_DIR="${KENKA_ASSET_DIR}")
set_source_files_properties(src/io/replay.cpp PROPERTIES COMPILE_DEFINITIONS "KENKA_BUILD_ID=\"${KENKA_BUILD_ID}\"")
if(KENKA_FUZZ)
  # clang 14's AddressSanitizer and UBSan take tens of minutes on the advection's inlined AVX2
  # kernels (25 min for this one file, against 13 s with coverage alone), which kept the
  # harnesses out of CI. The advection is no decoder: here it keeps libFuzzer's coverage and
  # loses the sanitizers, which the gcc ASan + UBSan suite (the asan preset) still runs it under.
  set_source_files_properties(src/wind/wind_advection.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=address,undefined")
endif()
