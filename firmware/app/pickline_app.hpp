// The `pickline` program: start-up (configuration, flags, the sizing pass and the one arena),
// the capture thread and the pipeline loop, the summary at exit. main() only calls this.
#pragma once

namespace pickline {

inline constexpr int kExitOk = 0;
inline constexpr int kExitStartupError = 1;  // bad configuration, source, output file ...
inline constexpr int kExitUsage = 2;         // bad command line

int runPickline(int argc, const char* const* argv);

}  // namespace pickline
