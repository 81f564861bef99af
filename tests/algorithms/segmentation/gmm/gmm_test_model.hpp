// A small hand-written two-class model for the GMM tests: orange fruit against green and grey.
#pragma once

namespace pickline::segmentation::test {

inline constexpr const char* kTwoClassModel =
    "# test model\n"
    "pickline-gmm 1\n"
    "crop citrus\n"
    "prior_foreground 0.1\n"
    "foreground 2\n"
    "component 0.6 230 130 30  200 40 10  40 150 20  10 20 100\n"
    "component 0.4 190 100 20  300 0 0  0 200 0  0 0 80\n"
    "background 2\n"
    "component 0.5 40 80 30  400 100 0  100 400 0  0 0 300\n"
    "component 0.5 160 160 160  900 0 0  0 900 0  0 0 900\n";

}  // namespace pickline::segmentation::test
