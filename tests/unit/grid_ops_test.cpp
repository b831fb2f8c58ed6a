// grid_ops (issue 16): the one distance transform and component labelling, against brute force on random masks.
#include "ag/grid_ops.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <vector>

namespace ag {
namespace {

std::vector<uint8_t> randomMask(int w, int h, double p, unsigned seed) {
    std::mt19937 rng(seed);
    std::bernoulli_distribution on(p);
    std::vector<uint8_t> m(static_cast<size_t>(w) * h);
    for (uint8_t &c : m) {
        c = on(rng) ? 1 : 0;
    }
    return m;
}

TEST(GridOps, DistanceTransformIsExactEuclidean) {
    const int w = 37;
    const int h = 23;
    for (unsigned seed = 1; seed <= 5; ++seed) {
        const std::vector<uint8_t> blocked = randomMask(w, h, 0.02 * seed, seed);
        const std::vector<float> d = distanceToBlocked(blocked, w, h);
        for (int r = 0; r < h; ++r) {
            for (int c = 0; c < w; ++c) {
                double best = 1e300;
                for (int rr = 0; rr < h; ++rr) {
                    for (int cc = 0; cc < w; ++cc) {
                        if (blocked[static_cast<size_t>(rr) * w + cc] != 0) {
                            best = std::min(best, std::hypot(rr - r, cc - c));
                        }
                    }
                }
                ASSERT_NEAR(d[static_cast<size_t>(r) * w + c], best, 1e-4) << "cell " << c << "," << r;
            }
        }
    }
}

TEST(GridOps, NothingBlockedIsFarEverywhere) {
    const std::vector<float> d = distanceToBlocked(std::vector<uint8_t>(12, 0), 4, 3);
    for (float v : d) {
        EXPECT_GE(v, 1e9f);
    }
}

TEST(GridOps, ComponentsAreFourConnectedInRasterOrder) {
    const int w = 41;
    const int h = 29;
    for (unsigned seed = 1; seed <= 5; ++seed) {
        const std::vector<uint8_t> mask = randomMask(w, h, 0.45 + 0.05 * seed, seed);
        const Components comps = components4(mask, w, h);
        // Reference: flood fill from each unlabelled cell in raster order.
        std::vector<int32_t> ref(mask.size(), -1);
        int32_t n = 0;
        for (size_t s = 0; s < mask.size(); ++s) {
            if (mask[s] == 0 || ref[s] >= 0) {
                continue;
            }
            std::vector<size_t> stack{s};
            ref[s] = n;
            while (!stack.empty()) {
                const size_t v = stack.back();
                stack.pop_back();
                const int r = static_cast<int>(v) / w;
                const int c = static_cast<int>(v) % w;
                const int nc[4] = {c - 1, c + 1, c, c};
                const int nr[4] = {r, r, r - 1, r + 1};
                for (int k = 0; k < 4; ++k) {
                    if (nc[k] >= 0 && nc[k] < w && nr[k] >= 0 && nr[k] < h) {
                        const size_t u = static_cast<size_t>(nr[k]) * w + nc[k];
                        if (mask[u] != 0 && ref[u] < 0) {
                            ref[u] = n;
                            stack.push_back(u);
                        }
                    }
                }
            }
            ++n;
        }
        EXPECT_EQ(comps.count, n);
        EXPECT_EQ(comps.id, ref);
    }
}

} // namespace
} // namespace ag
