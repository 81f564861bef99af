// pickline-overlay's command line, apart from main() so that tests can run it.
#pragma once

#include <cstdio>

namespace pickline {

// Exit status: 0 written, 1 an input could not be read or the PNG not written, 2 bad usage.
int runOverlay(int argc, const char* const* argv, std::FILE* out, std::FILE* err);

}  // namespace pickline
