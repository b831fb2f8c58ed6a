// ag_bench_io (issue 16): map loading and the label PNG round trip, the speeds the image I/O must keep.
//   load/png_8bit    decode a grey 8-bit PNG map from memory and classify its cells (decodeMapImage)
//   load/pgm         the same map as binary PGM
//   labels/encode    encodeLabelPng of a 16-bit label image of the same size
//   labels/decode    loadLabelImage of that PNG from a file (the eval / sweep path)
// On a ~4 MP map (Freiburg101 x2 from ../shared when present, else the office map x3). MP/s as a counter.
//   build/tests/bench/ag_bench_io
#include "ag/fs_util.hpp"
#include "ag/map_io.hpp"

#include <benchmark/benchmark.h>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

namespace {

const std::string kSrc = AG_SOURCE_DIR;

struct Fixture {
    int w = 0;
    int h = 0;
    std::string png;
    std::string pgm;
    std::vector<uint16_t> labels;
    std::string labelPng;
    std::string labelFile;
};

const Fixture &fixture() {
    static Fixture f = [] {
        Fixture x;
        const std::string shared = kSrc + "/../shared/maps/bormann/Freiburg101_scan.png";
        const bool have = std::filesystem::exists(shared);
        const ag::OccupancyGrid g = ag::loadMap(have ? shared : kSrc + "/maps/office.yaml", ag::MapParams{});
        const int k = have ? 2 : 3;
        x.w = g.meta.width * k;
        x.h = g.meta.height * k;
        cv::Mat grey(x.h, x.w, CV_8U);
        x.labels.resize(static_cast<size_t>(x.w) * x.h);
        for (int r = 0; r < x.h; ++r) {
            for (int c = 0; c < x.w; ++c) {
                const uint8_t v = g.grey[static_cast<size_t>(r / k) * g.meta.width + c / k];
                grey.at<uint8_t>(r, c) = v;
                x.labels[static_cast<size_t>(r) * x.w + c] =
                    v > 250 ? static_cast<uint16_t>(1 + (c / 40) + (r / 40) * 97) : 0;
            }
        }
        std::vector<uint8_t> buf;
        cv::imencode(".png", grey, buf);
        x.png.assign(buf.begin(), buf.end());
        x.pgm = "P5\n" + std::to_string(x.w) + " " + std::to_string(x.h) + "\n255\n";
        x.pgm.append(reinterpret_cast<const char *>(grey.data), grey.total());
        x.labelPng = ag::encodeLabelPng(x.labels, x.w, x.h);
        x.labelFile = (std::filesystem::temp_directory_path() / "ag_bench_io_labels.png").string();
        ag::writeFileAtomic(x.labelFile, x.labelPng);
        return x;
    }();
    return f;
}

void report(benchmark::State &st, const Fixture &f) {
    st.counters["MP"] = static_cast<double>(f.w) * f.h / 1e6;
    st.counters["MP/s"] = benchmark::Counter(
        static_cast<double>(f.w) * f.h / 1e6 * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

void loadPng(benchmark::State &st) {
    const Fixture &f = fixture();
    const ag::MapParams mp;
    for (auto _ : st) {
        benchmark::DoNotOptimize(ag::decodeMapImage(f.png, "bench.png", mp, 0.05, false, 0.65, 0.196));
    }
    report(st, f);
}

void loadPgm(benchmark::State &st) {
    const Fixture &f = fixture();
    const ag::MapParams mp;
    for (auto _ : st) {
        benchmark::DoNotOptimize(ag::decodeMapImage(f.pgm, "bench.pgm", mp, 0.05, false, 0.65, 0.196));
    }
    report(st, f);
}

void labelsEncode(benchmark::State &st) {
    const Fixture &f = fixture();
    for (auto _ : st) {
        benchmark::DoNotOptimize(ag::encodeLabelPng(f.labels, f.w, f.h));
    }
    report(st, f);
}

void labelsDecode(benchmark::State &st) {
    const Fixture &f = fixture();
    for (auto _ : st) {
        int w = 0;
        int h = 0;
        benchmark::DoNotOptimize(ag::loadLabelImage(f.labelFile, w, h));
    }
    report(st, f);
}

} // namespace

BENCHMARK(loadPng)->Name("load/png_8bit")->Unit(benchmark::kMillisecond);
BENCHMARK(loadPgm)->Name("load/pgm")->Unit(benchmark::kMillisecond);
BENCHMARK(labelsEncode)->Name("labels/encode")->Unit(benchmark::kMillisecond);
BENCHMARK(labelsDecode)->Name("labels/decode")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
