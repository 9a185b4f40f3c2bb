#pragma once
// The unit conversions of the VN-100's ASCII and binary outputs (degrees, Gauss, kPa) to SI, one
// home for both decoders.
#include <numbers>

namespace imuwb::protocol::si {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;
inline constexpr double kGaussToTesla = 1e-4;
inline constexpr double kKpaToPa = 1e3;

}  // namespace imuwb::protocol::si
