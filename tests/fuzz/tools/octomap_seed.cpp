/* ompl_scope fuzzing: writes OctoMap seeds from a real point cloud, for run_fuzzers.sh.
   Usage: fuzz_octomap_seed IN.pcd MAX_POINTS RES OUT_STEM -> OUT_STEM.bt and OUT_STEM.ot
   (the first MAX_POINTS points, inserted as occupied at resolution RES, then pruned). */
#include "ompl_scope/world/Loaders.h"

#include <octomap/OcTree.h>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char **argv)
{
    if (argc != 5)
    {
        std::fprintf(stderr, "usage: %s IN.pcd MAX_POINTS RES OUT_STEM\n", argv[0]);
        return 2;
    }
    try
    {
        const auto pts = ompl_scope::loadPcd(argv[1]);
        const std::size_t n = std::min<std::size_t>(pts.size(), std::strtoul(argv[2], nullptr, 10));
        octomap::OcTree tree(std::strtod(argv[3], nullptr));
        for (std::size_t i = 0; i < n; ++i)
            tree.updateNode(octomap::point3d((float)pts[i].x(), (float)pts[i].y(), (float)pts[i].z()), true);
        tree.updateNode(octomap::point3d(0.f, 0.f, 0.f), false);  // one free leaf too
        tree.prune();
        const std::string stem = argv[4];
        if (!tree.writeBinary(stem + ".bt") || !tree.write(stem + ".ot"))
            return 1;
    }
    catch (const std::exception &e)
    {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
