// pickline-handeye: see handeye_cli.hpp and README.md.
#include <cstdio>

#include "tools/handeye/handeye_cli.hpp"

int main(int argc, char** argv) {
    return pickline::handeye::runHandEye(argc, argv, stdout, stderr);
}
