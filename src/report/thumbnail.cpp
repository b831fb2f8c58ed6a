#include "thumbnail.hpp"

#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/image_io.hpp"

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace ag::report::detail {

namespace {

bool thumbnail(const std::string &src, const std::string &dst, int maxW, int maxH) {
    // Read through the tool's one PNG reader (ag/image_io.hpp): RGB(A) or grey(+alpha), 8 or 16 bit.
    Image png = decodePng(readFile(src), src);
    if (png.width <= 0 || png.height <= 0 || png.channels < 1 || png.channels > 4) {
        return false;
    }
    cv::Mat img(png.height, png.width, CV_MAKETYPE(png.bitDepth == 16 ? CV_16U : CV_8U, png.channels), png.data.data());
    if (img.depth() != CV_8U) {
        img.convertTo(img, CV_8U, 1.0 / 257.0);
    }
    if (img.channels() == 1) {
        cv::cvtColor(img, img, cv::COLOR_GRAY2RGB);
    } else if (img.channels() == 2 || img.channels() == 4) {
        // Composite on white: a thumbnail of a transparent layer stack must not turn black.
        const int n = img.channels();
        const int colours = n - 1;
        cv::Mat rgb(img.rows, img.cols, CV_8UC3);
        for (int r = 0; r < img.rows; ++r) {
            const uchar *s = img.ptr<uchar>(r);
            uchar *d = rgb.ptr<uchar>(r);
            for (int c = 0; c < img.cols; ++c) {
                const uchar *px = s + static_cast<ptrdiff_t>(c) * n;
                const int a = px[colours];
                for (int k = 0; k < 3; ++k) {
                    const int v = px[colours == 1 ? 0 : k];
                    d[3 * c + k] = static_cast<uchar>((v * a + 255 * (255 - a) + 127) / 255);
                }
            }
        }
        img = rgb;
    }
    const double scale = std::min({1.0, static_cast<double>(maxW) / img.cols, static_cast<double>(maxH) / img.rows});
    if (scale < 1.0) {
        cv::Mat small;
        cv::resize(img, small,
                   cv::Size(std::max(1, static_cast<int>(img.cols * scale + 0.5)),
                            std::max(1, static_cast<int>(img.rows * scale + 0.5))),
                   0, 0, cv::INTER_AREA);
        img = small;
    }
    if (!img.isContinuous()) {
        img = img.clone();
    }
    const Image out{img.cols, img.rows, 3, 8, std::vector<uint8_t>(img.data, img.data + img.total() * 3)};
    writeFileAtomic(dst, encodePng(out));
    return true;
}

} // namespace

bool makeThumbnail(const std::string &src, const std::string &dst, int maxW, int maxH) {
    // A missing thumbnail only costs the gallery a bigger image; it must never fail the job.
    try {
        return thumbnail(src, dst, maxW, maxH);
    } catch (const cv::Exception &) {
        return false;
    } catch (const Error &) {
        return false;
    }
}

} // namespace ag::report::detail
