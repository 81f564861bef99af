// pickline-overlay: truth (yellow) and targets (red) drawn over a frame's colour image.
#include <cstdio>

#include "tools/overlay/overlay_cli.hpp"

int main(int argc, char** argv) { return pickline::runOverlay(argc, argv, stdout, stderr); }
