// The results that wait for their store (issue #36): a store that is down or locked must not
// lose a match, nor stop the next. Each result goes into the spool folder first, as its own
// file written whole (temp file, fsync, rename), and leaves it only once a store has it; a
// store that has it already (a result written, then the process stopped before its file
// went) answers "known", so each is written exactly once.
#pragma once

#include <string>
#include <vector>

#include "results/match_result.hpp"
#include "results/result_store.hpp"

namespace kenka::results {

struct Delivery {
  int written = 0, known = 0, waiting = 0;
  std::string why;  // the last failure, where one waits
};

class ResultSpool {
 public:
  // The folder is made where missing. Throws StoreError where it cannot be.
  explicit ResultSpool(std::string dir);
  // $XDG_STATE_HOME/kenka/results-spool, else ~/.local/state/kenka/results-spool.
  static std::string default_dir();
  // Writes the result into the spool. Throws StoreError.
  void add(const MatchResult& r);
  // Every waiting result into `store`, oldest first: each one the store takes (or has) leaves
  // the spool; the first failure stops the delivery and is said in `why`. A file that is not a
  // result is moved aside (`.bad`), named in `why`, and not tried again.
  Delivery deliver(ResultStore& store);
  // How many wait.
  std::size_t waiting() const;
  const std::string& dir() const { return dir_; }

 private:
  std::vector<std::string> files() const;
  std::string dir_;
};

}  // namespace kenka::results
