// What a host does with a finished match (issue #36): into the spool, then into the store, and
// a line for the log saying which (with the players' new ratings), or why it waits.
#pragma once

#include <functional>
#include <string>

#include "cli/json_out.hpp"
#include "results/match_result.hpp"

namespace kenka::cli {

// `url`: the store (empty: the default SQLite file); `spool_dir` empty: the default spool.
void keep_result(const std::string& url, const std::string& spool_dir, const results::MatchResult& r,
                 const std::function<void(const std::string&, const Json&)>& log);

// At a host's start: the store opened (its migrations applied) and what waits in the spool
// delivered, or a line saying why not (the match is played all the same; its result waits).
void check_store(const std::string& url, const std::function<void(const std::string&, const Json&)>& log);

// A replay by its file, or by its match's id in the results store (`meadow-3f2a/9c01e4d2...`,
// as `kenka results` lists it): the path to read. `url` as --results has it ("" or "default":
// the default store). A name that is neither is returned as it is, for the reader to refuse.
std::string replay_path_of(const std::string& file_or_match, const std::string& url);

}  // namespace kenka::cli
