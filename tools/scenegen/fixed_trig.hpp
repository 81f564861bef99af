// Sine and cosine from a fixed polynomial, so that angles turned into geometry give the same bits
// on every machine (glibc's sin/cos differ between x86 FMA and aarch64 code paths).
#pragma once

namespace pickline::scenegen {

inline constexpr double kPi = 3.14159265358979323846;

// Both accurate to about 1e-15 for |angle_rad| up to a few thousand.
double fixedSin(double angle_rad) noexcept;
double fixedCos(double angle_rad) noexcept;

}  // namespace pickline::scenegen
