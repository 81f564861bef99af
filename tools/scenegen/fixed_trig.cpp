#include "tools/scenegen/fixed_trig.hpp"

#include <cmath>

namespace pickline::scenegen {

namespace {

// Taylor series of sin on [-pi/4, pi/4], evaluated by Horner's rule: the terms up to x^17 leave an
// error far below one ulp there.
double sinKernel(double x) noexcept {
    const double x2 = x * x;
    double s = 1.0 / 355687428096000.0;  // 1/17!
    s = s * x2 - 1.0 / 1307674368000.0;   // 1/15!
    s = s * x2 + 1.0 / 6227020800.0;      // 1/13!
    s = s * x2 - 1.0 / 39916800.0;        // 1/11!
    s = s * x2 + 1.0 / 362880.0;          // 1/9!
    s = s * x2 - 1.0 / 5040.0;            // 1/7!
    s = s * x2 + 1.0 / 120.0;             // 1/5!
    s = s * x2 - 1.0 / 6.0;               // 1/3!
    return x + x * x2 * s;
}

double cosKernel(double x) noexcept {
    const double x2 = x * x;
    double c = 1.0 / 6402373705728000.0;  // 1/18!
    c = c * x2 - 1.0 / 20922789888000.0;   // 1/16!
    c = c * x2 + 1.0 / 87178291200.0;      // 1/14!
    c = c * x2 - 1.0 / 479001600.0;        // 1/12!
    c = c * x2 + 1.0 / 3628800.0;          // 1/10!
    c = c * x2 - 1.0 / 40320.0;            // 1/8!
    c = c * x2 + 1.0 / 720.0;              // 1/6!
    c = c * x2 - 1.0 / 24.0;               // 1/4!
    c = c * x2 + 0.5;
    return 1.0 - x2 * c;
}

// angle = quadrant * pi/2 + remainder, remainder in [-pi/4, pi/4]. std::nearbyint is exact and
// the same everywhere (IEEE rounding), unlike the transcendental functions.
double reduce(double angle_rad, long& quadrant) noexcept {
    const double q = std::nearbyint(angle_rad * (2.0 / kPi));
    quadrant = static_cast<long>(q);
    // pi/2 split in two parts so the subtraction keeps its accuracy for moderate angles.
    constexpr double kHalfPiHigh = 1.57079632673412561417e+00;
    constexpr double kHalfPiLow = 6.07710050650619224932e-11;
    return (angle_rad - q * kHalfPiHigh) - q * kHalfPiLow;
}

}  // namespace

double fixedSin(double angle_rad) noexcept {
    long quadrant = 0;
    const double r = reduce(angle_rad, quadrant);
    switch (quadrant & 3) {
        case 0: return sinKernel(r);
        case 1: return cosKernel(r);
        case 2: return -sinKernel(r);
        default: return -cosKernel(r);
    }
}

double fixedCos(double angle_rad) noexcept {
    long quadrant = 0;
    const double r = reduce(angle_rad, quadrant);
    switch (quadrant & 3) {
        case 0: return cosKernel(r);
        case 1: return -sinKernel(r);
        case 2: return -cosKernel(r);
        default: return sinKernel(r);
    }
}

}  // namespace pickline::scenegen
