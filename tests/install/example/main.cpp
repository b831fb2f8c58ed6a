#include <ag/map_io.hpp>
#include <ag/pipeline.hpp>
#include <cstdio>

int main(int argc, char **argv) {
    const ag::Params params; // defaults; see include/ag/params.hpp
    const ag::OccupancyGrid map = argc > 1 ? ag::loadMap(argv[1], params.map) : ag::defaultMap(params.map);
    ag::BuildContext ctx;
    const ag::PipelineResult r = ag::runPipeline(map, params, ctx);
    for (const ag::Area &a : r.areaGraph.areas) {
        std::printf("area %d: %s, %.2f m2, %zu passages\n", a.id, ag::areaKindName(a.kind), a.areaM2,
                    a.passages.size());
    }
}
