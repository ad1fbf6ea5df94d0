// What kenka serve's /metrics says (issue #36, server/match_registry.hpp): Prometheus' text
// format 0.0.4 (https://prometheus.io/docs/instrumenting/exposition_formats/), checked line by
// line by its grammar: a HELP and a TYPE before each family, then `name{labels} value`, the
// label values escaped.
#include "server/match_registry.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <set>
#include <sstream>

namespace kenka::server {
namespace {

TEST(MatchRegistry, LabelValuesAreEscaped) {
  EXPECT_EQ(prometheus_label("plain-id.1"), "plain-id.1");
  EXPECT_EQ(prometheus_label("a\"b\\c\nd"), "a\\\"b\\\\c\\nd");
}

TEST(MatchRegistry, AServerWithNoMatchSaysSoInTheExpositionFormat) {
  MatchRegistry r;
  const std::string text = r.prometheus(3);
  const std::regex sample(
      R"(^[a-zA-Z_:][a-zA-Z0-9_:]*(\{([a-zA-Z_][a-zA-Z0-9_]*="([^"\\]|\\.)*",?)*\})? -?[0-9.e+-]+$)");
  const std::regex help(R"(^# HELP [a-zA-Z_:][a-zA-Z0-9_:]* .+$)");
  const std::regex type(R"(^# TYPE ([a-zA-Z_:][a-zA-Z0-9_:]*) (gauge|counter)$)");
  std::istringstream in(text);
  std::set<std::string> typed;
  std::string line, last_type;
  int samples = 0;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, type)) {
      EXPECT_TRUE(typed.insert(m[1]).second) << "a second TYPE for " << m[1];
      last_type = m[1];
    } else if (std::regex_match(line, help)) {
    } else {
      EXPECT_TRUE(std::regex_match(line, sample)) << line;
      EXPECT_EQ(line.compare(0, last_type.size(), last_type), 0) << line << " outside its family " << last_type;
      ++samples;
    }
  }
  EXPECT_GT(samples, 0);
  EXPECT_NE(text.find("kenka_result_spool_length 3\n"), std::string::npos);
  EXPECT_NE(text.find("kenka_ready 0\n"), std::string::npos);  // not before the server says so
  r.set_ready(true);
  EXPECT_NE(r.prometheus(0).find("kenka_ready 1\n"), std::string::npos);
  EXPECT_TRUE(r.healthy(0));
  r.set_finished();
  EXPECT_FALSE(r.ready());
  EXPECT_FALSE(r.healthy(0));
}

}  // namespace
}  // namespace kenka::server
