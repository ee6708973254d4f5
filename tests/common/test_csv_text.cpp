// common/csv_text: a field written by csv_field reads back through csv_fields; numeric lines split
// at every comma.

#include "common/csv_text.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using hybridnav::common::csv_field;
using hybridnav::common::csv_fields;
using hybridnav::common::plain_csv_fields;

TEST_CASE("csv_field quotes only what needs it and csv_fields reads it back", "[csv]") {
  CHECK(csv_field("plain") == "plain");
  CHECK(csv_field("a,b") == "\"a,b\"");
  CHECK(csv_field("say \"hi\"") == "\"say \"\"hi\"\"\"");
  CHECK(csv_field("two\nlines\n") == "two | lines");
  CHECK(csv_field("cr\r\n") == "cr");
  const std::vector<std::string> texts = {"0.5", "collision", "robots 1, 2: \"too close\"", "", "x,y,z"};
  std::string line;
  for (std::size_t i = 0; i < texts.size(); ++i) line += (i ? "," : "") + csv_field(texts[i]);
  CHECK(csv_fields(line) == texts);
  CHECK(csv_fields(line + "\r") == texts);
}

TEST_CASE("plain_csv_fields splits at every comma and keeps empty fields", "[csv]") {
  const auto f = plain_csv_fields("1,,2.5,");
  REQUIRE(f.size() == 4);
  CHECK(f[0] == "1");
  CHECK(f[1].empty());
  CHECK(f[2] == "2.5");
  CHECK(f[3].empty());
  CHECK(plain_csv_fields("").size() == 1);
}
