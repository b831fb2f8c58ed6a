// Colour vision deficiency simulation (Machado et al. 2009, severity 1.0) and CIE76 ΔE.
#include "ag/render/colour_vision.hpp"

#include <algorithm>
#include <cmath>

namespace ag::render {

namespace {

using Mat3 = std::array<std::array<double, 3>, 3>;

// Machado, Oliveira, Fernandes: "A Physiologically-based Model for Simulation of Color Vision Deficiency",
// IEEE TVCG 15(6), 2009; the matrices for severity 1.0, to be applied to linear RGB.
const Mat3 kDeuteranopia = {
    {{0.367322, 0.860646, -0.227968}, {0.280085, 0.672501, 0.047413}, {-0.011820, 0.042940, 0.968881}}};
const Mat3 kProtanopia = {
    {{0.152286, 1.052583, -0.204868}, {0.114503, 0.786281, 0.099216}, {-0.003882, -0.048116, 1.051998}}};
const Mat3 kTritanopia = {
    {{1.255528, -0.076749, -0.178779}, {-0.078411, 0.930809, 0.147602}, {0.004733, 0.691367, 0.303900}}};

double toLinear(uint8_t v) {
    const double c = v / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

uint8_t fromLinear(double c) {
    c = std::clamp(c, 0.0, 1.0);
    const double g = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
    return static_cast<uint8_t>(std::lround(g * 255.0));
}

std::array<double, 3> lab(Color c) {
    const double r = toLinear(c.r);
    const double g = toLinear(c.g);
    const double b = toLinear(c.b);
    const double x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
    const double y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
    const double z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
    auto f = [](double t) { return t > 216.0 / 24389.0 ? std::cbrt(t) : (24389.0 / 27.0 * t + 16.0) / 116.0; };
    const double fx = f(x);
    const double fy = f(y);
    const double fz = f(z);
    return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

} // namespace

const std::array<Vision, 4> &allVisions() {
    static const std::array<Vision, 4> kAll = {Vision::kNormal, Vision::kDeuteranopia, Vision::kProtanopia,
                                               Vision::kTritanopia};
    return kAll;
}

const char *visionName(Vision v) {
    switch (v) {
    case Vision::kDeuteranopia:
        return "deuteranopia";
    case Vision::kProtanopia:
        return "protanopia";
    case Vision::kTritanopia:
        return "tritanopia";
    case Vision::kNormal:
        break;
    }
    return "normal";
}

Color simulateVision(Color c, Vision v) {
    if (v == Vision::kNormal) {
        return c;
    }
    const Mat3 &m = v == Vision::kDeuteranopia ? kDeuteranopia : v == Vision::kProtanopia ? kProtanopia : kTritanopia;
    const std::array<double, 3> in = {toLinear(c.r), toLinear(c.g), toLinear(c.b)};
    std::array<uint8_t, 3> out{};
    for (size_t i = 0; i < 3; ++i) {
        out[i] = fromLinear(m[i][0] * in[0] + m[i][1] * in[1] + m[i][2] * in[2]);
    }
    return Color{out[0], out[1], out[2], c.a};
}

double deltaE(Color a, Color b) {
    const std::array<double, 3> la = lab(a);
    const std::array<double, 3> lb = lab(b);
    return std::sqrt((la[0] - lb[0]) * (la[0] - lb[0]) + (la[1] - lb[1]) * (la[1] - lb[1]) +
                     (la[2] - lb[2]) * (la[2] - lb[2]));
}

double worstDeltaE(Color a, Color b) {
    double worst = 1e300;
    for (Vision v : allVisions()) {
        worst = std::min(worst, deltaE(simulateVision(a, v), simulateVision(b, v)));
    }
    return worst;
}

Color over(Color fg, Color bg) {
    const double t = fg.a / 255.0;
    auto mix = [&](uint8_t f, uint8_t b) { return static_cast<uint8_t>(std::lround(f * t + b * (1.0 - t))); };
    return Color{mix(fg.r, bg.r), mix(fg.g, bg.g), mix(fg.b, bg.b), 255};
}

} // namespace ag::render
