// What kenka serve's /metrics says (issue #36, server/match_registry.hpp): Prometheus' text
// format 0.0.4 (https://prometheus.io/docs/instrumenting/exposition_formats/), checked line by
// line by its grammar: a HELP and a TYPE before each family, then `name{labels} value`, the
// label values escaped.
#include "server/match_registry.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <set>
#include <sstream>

namespace kenka::server {
namespace {

TEST(MatchRegistry, LabelValuesAreEscaped) {
  EXPECT_EQ(prometheus_label("plain-id.1"), "plain-id.1");
  EXPECT_EQ(prometheus_label("a\"b\\c\nd"), "a\\\"b\\\\c\\nd");
}

// The exposition format's grammar for a name, and for a sample line: name, then optional
// {label="value",...} (values with \\, \" and \n escaped), a space and a number.
bool metric_name(const std::string& s, std::size_t& i) {
  const auto first = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == ':'; };
  if (i >= s.size() || !first(s[i])) return false;
  while (i < s.size() && (first(s[i]) || std::isdigit(static_cast<unsigned char>(s[i])))) ++i;
  return true;
}

bool sample_line(const std::string& s, std::string& name) {
  std::size_t i = 0;
  if (!metric_name(s, i)) return false;
  name = s.substr(0, i);
  if (i < s.size() && s[i] == '{') {
    ++i;
    while (i < s.size() && s[i] != '}') {
      const std::size_t label = i;
      if (!metric_name(s, i) || s.compare(label, 2, "__") == 0) return false;
      if (s.compare(i, 2, "=\"") != 0) return false;
      i += 2;
      while (i < s.size() && s[i] != '"') {
        if (s[i] == '\\') {
          if (i + 1 >= s.size() || (s[i + 1] != '\\' && s[i + 1] != '"' && s[i + 1] != 'n')) return false;
          ++i;
        }
        ++i;
      }
      if (i >= s.size()) return false;
      ++i;  // the closing quote
      if (i < s.size() && s[i] == ',') ++i;
    }
    if (i >= s.size()) return false;
    ++i;  // '}'
  }
  if (i >= s.size() || s[i] != ' ') return false;
  const std::string value = s.substr(i + 1);
  char* end = nullptr;
  std::strtod(value.c_str(), &end);
  return !value.empty() && *end == '\0';
}

TEST(MatchRegistry, TheLineGrammarItselfRefusesWhatIsNotASample) {
  std::string n;
  EXPECT_TRUE(sample_line("kenka_up 1", n));
  EXPECT_TRUE(sample_line("kenka_x{match=\"a\\\"b\",label=\"\"} 0.25", n));
  EXPECT_FALSE(sample_line("kenka_x{match=\"a\"} ", n));
  EXPECT_FALSE(sample_line("kenka_x{match=a} 1", n));
  EXPECT_FALSE(sample_line("1kenka 1", n));
  EXPECT_FALSE(sample_line("kenka_x{match=\"a\\q\"} 1", n));
}

TEST(MatchRegistry, AServerWithNoMatchSaysSoInTheExpositionFormat) {
  MatchRegistry r;
  const std::string text = r.prometheus(3);
  std::istringstream in(text);
  std::set<std::string> typed;
  std::string line, last_type;
  int samples = 0;
  while (std::getline(in, line)) {
    if (line.rfind("# TYPE ", 0) == 0) {
      std::istringstream w(line.substr(7));
      std::string name, type;
      w >> name >> type;
      EXPECT_TRUE(type == "gauge" || type == "counter") << line;
      EXPECT_TRUE(typed.insert(name).second) << "a second TYPE for " << name;
      last_type = name;
    } else if (line.rfind("# HELP ", 0) == 0) {
      EXPECT_GT(line.size(), 8u);
    } else {
      std::string name;
      EXPECT_TRUE(sample_line(line, name)) << line;
      EXPECT_EQ(name, last_type) << line << " outside its family " << last_type;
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
