#pragma once
// Gallery thumbnails: read and written through ag/image_io.hpp, scaled with OpenCV (which stays in the .cpp).
#include <string>

namespace ag::report::detail {

/// Writes a PNG thumbnail of the image `src` into `dst`, fitted into maxW x maxH (never enlarged), transparent
/// pixels composited on white. @return false if `src` cannot be read (the gallery then shows the full image).
bool makeThumbnail(const std::string &src, const std::string &dst, int maxW, int maxH);

} // namespace ag::report::detail
