// The planner benchmark (bench-plan, issue 14): pairs, queries and statistics, returned to the command line.
#include "ag/plan_bench.hpp"

#include "ag/errors.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

namespace ag {

namespace {

double median(std::vector<double> v) {
    if (v.empty()) {
        return std::nan("");
    }
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace

PlanBenchSummary summarisePairs(const std::vector<const PlanBenchPair *> &pairs, int k) {
    std::vector<double> len;
    std::vector<double> time;
    std::vector<double> areas;
    std::vector<double> lenRatio;
    std::vector<double> speedup;
    PlanBenchSummary s;
    for (const PlanBenchPair *row : pairs) {
        const PlanResult &r = row->r[static_cast<size_t>(k)];
        const PlanResult &g = row->r[0];
        s.sameFoundAsGrid += r.found == g.found ? 1 : 0;
        time.push_back(r.timeMs);
        s.fallbacks += r.fallback ? 1 : 0;
        if (!r.found) {
            continue;
        }
        ++s.found;
        len.push_back(r.lengthM);
        areas.push_back(static_cast<double>(r.areas.size()));
        if (g.found && g.lengthM > 0.0) {
            lenRatio.push_back(r.lengthM / g.lengthM);
        }
        if (r.timeMs > 0.0) {
            speedup.push_back(g.timeMs / r.timeMs);
        }
    }
    s.queries = static_cast<int>(pairs.size());
    s.medianLengthM = median(len);
    s.medianTimeMs = median(time);
    s.meanTimeMs =
        time.empty() ? 0.0 : std::accumulate(time.begin(), time.end(), 0.0) / static_cast<double>(time.size());
    s.maxTimeMs = time.empty() ? 0.0 : *std::max_element(time.begin(), time.end());
    s.medianAreasCrossed = median(areas);
    s.lengthRatioMedian = median(lenRatio);
    s.lengthRatioWorst = lenRatio.empty() ? std::nan("") : *std::max_element(lenRatio.begin(), lenRatio.end());
    s.speedupMedian = median(speedup);
    return s;
}

PlanBench benchPlanners(const Planning &planning, const PlanParams &params, int pairs, unsigned seed) {
    const PlanGrid &grid = planning.grid;
    const MapMeta &meta = grid.meta;
    // Pairs are drawn from the largest connected free region (the space a robot drives in), with a fixed seed.
    std::vector<int32_t> compSize(static_cast<size_t>(grid.components), 0);
    for (const int32_t c : grid.component) {
        if (c >= 0) {
            ++compSize[static_cast<size_t>(c)];
        }
    }
    if (compSize.empty()) {
        throw InputError("bench-plan: " + meta.name + ": no free space to plan in");
    }
    const auto big = static_cast<int32_t>(std::max_element(compSize.begin(), compSize.end()) - compSize.begin());
    std::vector<int32_t> cells;
    for (size_t i = 0; i < grid.component.size(); ++i) {
        if (grid.component[i] == big) {
            cells.push_back(static_cast<int32_t>(i));
        }
    }
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<size_t> pick(0, cells.size() - 1);
    const int w = meta.width;
    PlanWorkspace ws;
    PlanBench out;
    for (int q = 0; q < pairs; ++q) {
        const int32_t a = cells[pick(rng)];
        const int32_t b = cells[pick(rng)];
        PlanBenchPair row;
        row.start = {a % w + 0.5, a / w + 0.5};
        row.goal = {b % w + 0.5, b / w + 0.5};
        row.straightM = dist(row.start, row.goal) * meta.resolutionM;
        for (size_t k = 0; k < kBenchPlanners.size(); ++k) {
            row.r[k] = planPath(kBenchPlanners[k], planning, row.start, row.goal, params, ws);
        }
        out.pairs.push_back(std::move(row));
    }
    // "Long" queries: the quarter of pairs with the longest grid paths (across the building).
    std::vector<double> gridLens;
    for (const PlanBenchPair &r : out.pairs) {
        if (r.r[0].found) {
            gridLens.push_back(r.r[0].lengthM);
        }
    }
    std::sort(gridLens.begin(), gridLens.end());
    out.longCutM = gridLens.empty() ? 0.0 : gridLens[gridLens.size() * 3 / 4];
    std::vector<const PlanBenchPair *> all;
    std::vector<const PlanBenchPair *> longRows;
    for (const PlanBenchPair &r : out.pairs) {
        all.push_back(&r);
        if (r.r[0].found && r.r[0].lengthM >= out.longCutM) {
            longRows.push_back(&r);
        }
    }
    for (int k = 0; k < static_cast<int>(kBenchPlanners.size()); ++k) {
        out.all[static_cast<size_t>(k)] = summarisePairs(all, k);
        out.longest[static_cast<size_t>(k)] = summarisePairs(longRows, k);
    }
    return out;
}

} // namespace ag
