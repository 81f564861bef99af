// pickline-evaluate's command line, apart from main() so that tests can run it.
#pragma once

#include <cstdio>

namespace pickline {

// Exit status: 0 scored, 1 an input could not be read or is malformed (message on `err`),
// 2 bad usage.
int runEvaluate(int argc, const char* const* argv, std::FILE* out, std::FILE* err);

}  // namespace pickline
