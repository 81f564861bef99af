// pickline-handeye: simulated capture sets and the eye-in-hand calibration with its report
// (tools/handeye/README.md). The command line lives here so that tests run it in-process.
#pragma once

#include <cstdio>

namespace pickline::handeye {

// Exit status: 0 done, 1 the input or the calibration failed (message on `err`), 2 bad usage.
int runHandEye(int argc, const char* const* argv, std::FILE* out, std::FILE* err);

}  // namespace pickline::handeye
