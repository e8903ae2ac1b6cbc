// Checks of option values whose messages say what was expected in a user's
// words ("--frames: expected a whole number, 0 or more; got 'abc'"), where
// CLI11's NonNegativeNumber prints its bounds as doubles, up to DBL_MAX in
// some 300 digits, and an integer option given 5.5 "could not convert".
#pragma once

#include <climits>
#include <string>

#include <CLI/CLI.hpp>

namespace oba::cli {

// An integer in [min, max], written as one ("5", not "5.0" nor "5e0").
// `why`, when given, is said beside the bounds: "expected a whole number
// from 1 to 99995 (<why>); got '0'".
CLI::Validator whole_number(int min = 0, int max = INT_MAX, const std::string& why = "");
// A finite number, 0 or more.
CLI::Validator non_negative_number();

}  // namespace oba::cli
