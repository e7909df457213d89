/* ompl_scope fuzzing: the OctoMap scene path on arbitrary bytes: loadOctomap as .bt and as .ot,
   then buildScene of a small problem over the same file (the leaf sampling of the scene builder). */
#include "FuzzSupport.h"
#include "FuzzTargets.h"

#include "ompl_scope/world/Loaders.h"
#include "ompl_scope/world/Problem.h"

namespace ompl_scope
{
    namespace fuzz
    {
        namespace octomap
        {
            int fuzzOne(const std::uint8_t *data, std::size_t size)
            {
                for (const char *ext : {".bt", ".ot"})
                {
                    TempInput in(data, size, ext);
                    underContract([&] { loadOctomap(in.path()); });
                    // A 3.2 m cube at 0.1 m around the origin: cheap, and OctoMap's centre.
                    Problem pb;
                    pb.path = "<fuzz problem>";
                    pb.scene.file = in.path();
                    pb.map_bounds = Box3{Eigen::Vector3d::Constant(-1.6), Eigen::Vector3d::Constant(1.6)};
                    pb.task_box = pb.map_bounds;
                    pb.start = Eigen::Vector3d(0.05, 0.05, 0.05);
                    pb.resolution = 0.1;
                    underContract([&] { buildScene(pb); });
                }
                return 0;
            }
        }  // namespace octomap
    }      // namespace fuzz
}  // namespace ompl_scope

OMPL_SCOPE_FUZZ_ENTRY(ompl_scope::fuzz::octomap)
