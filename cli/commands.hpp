#pragma once

#include <string>
#include <vector>

namespace kenka::cli {

// Each returns the process exit code: 0 ok, 1 the run failed, 2 bad usage or input.
int fly_command(const std::vector<std::string>& args);
int wind_command(const std::vector<std::string>& args);
int match_command(const std::vector<std::string>& args);
int replay_command(const std::vector<std::string>& args);
int replay_render_command(const std::vector<std::string>& args);  // replay_render_command.cpp
int host_command(const std::vector<std::string>& args);
int join_command(const std::vector<std::string>& args);
int bot_command(const std::vector<std::string>& args);
int spectate_command(const std::vector<std::string>& args);  // spectate_command.cpp
int certs_command(const std::vector<std::string>& args);     // certs_command.cpp
int kite_command(const std::vector<std::string>& args);      // kite_command.cpp
int ratings_command(const std::vector<std::string>& args);   // results_command.cpp
int results_command(const std::vector<std::string>& args);   // results_command.cpp
int serve_command(const std::vector<std::string>& args);     // serve_command.cpp
int list_command(const std::vector<std::string>& args);      // list_command.cpp

}  // namespace kenka::cli
