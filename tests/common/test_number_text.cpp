// common/number_text: the project's one way of writing numbers.

#include "common/number_text.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>

using namespace hybridnav::common;

TEST_CASE("shortest_text reads back to the same double and is the shortest such text", "[number_text]") {
  CHECK(shortest_text(0.1) == "0.1");
  CHECK(shortest_text(1e-07) == "1e-07");
  CHECK(shortest_text(-0.0) == "-0");
  CHECK(shortest_text(std::numeric_limits<double>::infinity()) == "inf");
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> exponent(-300.0, 300.0), mantissa(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double v = mantissa(rng) * std::pow(10.0, exponent(rng));
    CHECK(std::stod(shortest_text(v)) == v);
  }
}

TEST_CASE("significant_text and fixed_text round as printf does", "[number_text]") {
  CHECK(significant_text(0.000123456, 3) == "0.000123");
  CHECK(significant_text(1234567.0, 3) == "1.23e+06");
  CHECK(significant_text(2.5, 0) == "2");  // digits clamp to at least 1 (%.1g rounds half to even)
  CHECK(fixed_text(12.5, 1) == "12.5");
  CHECK(fixed_text(2.0 / 3.0, 3) == "0.667");
  CHECK(fixed_text(1.0, -4) == "1");  // decimals clamp to at least 0
}

TEST_CASE("exp_text writes e^x as a number inside a double's range and as e^x beyond it", "[number_text]") {
  CHECK(exp_text(0.0) == "1");
  CHECK(std::stod(exp_text(std::log(0.25))) == Approx(0.25).epsilon(1e-15));
  CHECK(std::stod(exp_text(-699.0)) > 0.0);
  CHECK(exp_text(2284.5) == "e^2284.5");  // the product barrier's b(x0) on swap50 is about e^2284
  CHECK(exp_text(-1000.25) == "e^-1000.25");
}

TEST_CASE("the file forms: a YAML float and a run file's number", "[number_text]") {
  CHECK(yaml_float_text(1.0) == "1.0");
  CHECK(yaml_float_text(-3.0) == "-3.0");
  CHECK(yaml_float_text(0.25) == "0.25");
  CHECK(yaml_float_text(1e20) == "1e+20");
  CHECK(yaml_float_text(std::numeric_limits<double>::infinity()) == "inf");
  CHECK(run_file_number(-0.0) == "0");
  CHECK(run_file_number(3.0) == "3");
  CHECK(run_file_number(0.1) == shortest_text(0.1));
  CHECK_THROWS_WITH(run_file_number(std::nan("")), Catch::Contains("non-finite"));
  CHECK_THROWS(run_file_number(-std::numeric_limits<double>::infinity()));
}

TEST_CASE("distance_text gives millimetres below a metre and metres above, three digits", "[number_text]") {
  CHECK(distance_text(0.011461106250432406) == "11.5 mm");
  CHECK(distance_text(0.005) == "5 mm");
  CHECK(distance_text(0.00025) == "0.25 mm");
  CHECK(distance_text(0.0) == "0 mm");
  CHECK(distance_text(1.41421356) == "1.41 m");
  CHECK(distance_text(-0.0123) == "-12.3 mm");
}
