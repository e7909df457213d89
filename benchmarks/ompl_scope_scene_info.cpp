/* ompl_scope_scene_info: what of a problem's task box the truth lets any planner reach and see. */
#include "harness/Cli.h"
#include "ompl_scope/world/Observability.h"
#include "ompl_scope/world/Problem.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace
{
    const char *kUsage =
        "usage: ompl_scope_scene_info --problem FILE [--maps DIR] [--spacing M] [--angle-step DEG]\n"
        "                             [--anywhere]\n"
        "Prints, as JSON, the task box volume, its occupied and free truth volume, the free volume the\n"
        "vehicle can reach, and the observable volume: what rays from reachable viewpoints (within the\n"
        "sensor's range and vertical field of view) cross or hit, the ceiling of any coverage figure.\n"
        "Viewpoints stay in the task box (where the planners' frontiers are) unless --anywhere.\n";

    double positive(const std::string &flag, const std::string &v)
    {
        const double d = ompl_scope::harness::cliNumber(flag, v);
        if (!(d > 0))
            throw ompl_scope::InputError("command line", flag, "expected a positive number, got '" + v + "'");
        return d;
    }
}  // namespace

int main(int argc, char **argv)
{
    using namespace ompl_scope;
    return harness::guardedMain(
        "ompl_scope_scene_info",
        [&]()
        {
            std::string problemFile, maps;
            ObservabilityOptions o;
            for (int i = 1; i < argc; ++i)
            {
                const std::string f = argv[i];
                auto value = [&]() { return ompl_scope::harness::cliValue(argc, argv, i); };
                if (f == "--problem")
                    problemFile = value();
                else if (f == "--maps")
                    maps = value();
                else if (f == "--spacing")
                    o.spacing = positive(f, value());
                else if (f == "--angle-step")
                    o.angle_step_deg = positive(f, value());
                else if (f == "--anywhere")
                    o.viewpoints_in_task_box = false;
                else if (f == "--help" || f == "-h")
                {
                    std::printf("%s", kUsage);
                    return 0;
                }
                else
                    throw InputError("command line", f, "unknown option");
            }
            if (problemFile.empty())
                throw InputError("command line", "--problem", "required");
            const Problem p = loadProblem(problemFile, maps);
            const Scene s = buildScene(p);
            o.clearance = p.vehicle.radius;
            o.range = p.sensor.range;
            o.vfov_deg = p.sensor.vfov_deg;
            const ObservabilityReport r = analyseObservability(*s.truth, p.task_box, p.start, o);
            std::printf(
                "{\n  \"problem\": \"%s\",\n  \"task_box_m3\": %.3f,\n  \"occupied_m3\": %.3f,\n"
                "  \"free_m3\": %.3f,\n  \"reachable_free_m3\": %.3f,\n  \"observable_m3\": %.3f,\n"
                "  \"viewpoints\": %zu,\n  \"viewpoints_in_task_box\": %s,\n  \"spacing_m\": %g,\n  \"angle_step_deg\": %g\n}\n",
                p.name.c_str(), r.task_box_m3, r.occupied_m3, r.free_m3, r.reachable_free_m3, r.observable_m3,
                r.viewpoints, o.viewpoints_in_task_box ? "true" : "false", o.spacing, o.angle_step_deg);
            return 0;
        });
}
