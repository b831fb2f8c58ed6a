#include "thumbnail.hpp"

#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/image_io.hpp"

#include <algorithm>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace ag::report::detail {

namespace {

bool thumbnail(const std::string &src, const std::string &dst, int maxW, int maxH) {
    cv::Mat img = cv::imread(src, cv::IMREAD_UNCHANGED);
    if (img.empty() || img.cols <= 0 || img.rows <= 0) {
        return false;
    }
    if (img.depth() != CV_8U) {
        img.convertTo(img, CV_8U, img.depth() == CV_16U ? 1.0 / 257.0 : 1.0);
    }
    if (img.channels() == 1) {
        cv::cvtColor(img, img, cv::COLOR_GRAY2BGR);
    } else if (img.channels() == 4) {
        // Composite on white: a thumbnail of a transparent layer stack must not turn black.
        cv::Mat bgr(img.rows, img.cols, CV_8UC3);
        for (int r = 0; r < img.rows; ++r) {
            const auto *s = img.ptr<cv::Vec4b>(r);
            auto *d = bgr.ptr<cv::Vec3b>(r);
            for (int c = 0; c < img.cols; ++c) {
                const int a = s[c][3];
                for (int k = 0; k < 3; ++k) {
                    d[c][k] = static_cast<uchar>((s[c][k] * a + 255 * (255 - a) + 127) / 255);
                }
            }
        }
        img = bgr;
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
    cv::cvtColor(img, img, cv::COLOR_BGR2RGB); // the tool's one PNG encoder (ag/image_io.hpp) takes RGB
    Image png;
    png.width = img.cols;
    png.height = img.rows;
    png.channels = 3;
    png.data.assign(img.data, img.data + img.total() * 3);
    writeFileAtomic(dst, encodePng(png));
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
