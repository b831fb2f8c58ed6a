#pragma once
/// @file colour_vision.hpp
/// Colour difference as people with and without colour vision deficiency see it: the simulation of Machado,
/// Oliveira and Fernandes (2009, severity 1) for deuteranopia, protanopia and tritanopia, applied in linear sRGB,
/// and CIE76 ΔE in CIELAB (D65). Used to choose area fills and by the styles' colour-vision test.
#include "ag/render/canvas.hpp"

#include <array>

namespace ag::render {

enum class Vision { kNormal, kDeuteranopia, kProtanopia, kTritanopia };

/// The four visions, normal first.
const std::array<Vision, 4> &allVisions();

/// "normal", "deuteranopia", "protanopia", "tritanopia".
const char *visionName(Vision v);

/// `c` as seen with vision `v` (alpha kept).
Color simulateVision(Color c, Vision v);

/// CIE76 ΔE between two opaque colours (alpha ignored).
double deltaE(Color a, Color b);

/// The smallest ΔE between `a` and `b` over the four visions.
double worstDeltaE(Color a, Color b);

/// `fg` composited over the opaque `bg` by fg's alpha; the result is opaque.
Color over(Color fg, Color bg);

} // namespace ag::render
