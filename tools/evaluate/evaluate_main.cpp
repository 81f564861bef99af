// pickline-evaluate: scores targets against a replay folder's ground truth (docs/evaluation.md).
#include <cstdio>

#include "tools/evaluate/evaluate_cli.hpp"

int main(int argc, char** argv) { return pickline::runEvaluate(argc, argv, stdout, stderr); }
