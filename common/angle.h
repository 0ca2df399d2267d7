// The one parser of angles and other multiples of pi written as text: a decimal number (0.785,
// -2, 1e-3), or pi, -pi, pi/N, K*pi, K*pi/N with K and N decimal numbers (3*pi/8, 0.5*pi).
// Spaces are ignored. Used by `run --phi`, the sweep grids (0:pi/2:7) and the benchmarks' NAME@PHI.
#pragma once

#include <string>

namespace l2d {

/// The value of `text` in radians; throws InputError("cannot read '<text>' as a number or a
/// multiple of pi") for anything else, for a non-finite value and for a division by 0.
double parse_angle(const std::string& text);

}  // namespace l2d
