#include <catch2/catch.hpp>
TEST_CASE("placeholder for the kinematic run tests", "[engine]") { CHECK(true); }
