#include "ompl_scope/planners/Registry.h"

#include "ompl_scope/planners/falcon/FalconPlanner.h"
#include "ompl_scope/planners/fuel/FaepPlanner.h"
#include "ompl_scope/planners/fuel/FuelPlanner.h"
#include "ompl_scope/planners/nearest_frontier/NearestFrontierPlanner.h"
#include "ompl_scope/planners/oracle/OraclePlanner.h"
#include "ompl_scope/planners/racer/RacerPlanner.h"
#include "ompl_scope/planners/scope/ScopePlanner.h"
#include "ompl_scope/util/Error.h"

namespace ompl_scope
{
    PlannerRegistry PlannerRegistry::builtin()
    {
        PlannerRegistry r;
        r.add("scope", [](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<ScopePlanner>(si); });
        r.add("falcon", [](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<FalconPlanner>(si); });
        r.add("fuel", [](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<FuelPlanner>(si); });
        r.add("racer", [](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<RacerPlanner>(si); });
        r.add("faep", [](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<FaepPlanner>(si); });
        r.add("oracle", [](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<OraclePlanner>(si); });
        r.add("nearest_frontier",
              [](const ompl::base::SpaceInformationPtr &si) { return std::make_shared<NearestFrontierPlanner>(si); });
        return r;
    }

    const ompl::base::PlannerAllocator &PlannerRegistry::allocator(const std::string &name) const
    {
        auto it = allocs_.find(name);
        if (it == allocs_.end())
        {
            std::string known;
            for (const auto &n : names())
                known += (known.empty() ? "" : ", ") + n;
            throw InputError("--planner", name, "unknown planner (known: " + known + ")");
        }
        return it->second;
    }

    std::vector<std::string> PlannerRegistry::names() const
    {
        std::vector<std::string> n;
        for (const auto &kv : allocs_)
            n.push_back(kv.first);
        return n;
    }

    void applyPlannerParams(ompl::base::Planner &planner, const std::vector<std::string> &assignments)
    {
        for (const auto &a : assignments)
        {
            const auto eq = a.find('=');
            if (eq == std::string::npos || eq == 0)
                throw InputError("--param", a, "expected key=value");
            const std::string key = a.substr(0, eq), value = a.substr(eq + 1);
            auto &params = planner.params();
            if (!params.hasParam(key))
            {
                std::vector<std::string> names;
                params.getParamNames(names);
                std::string known;
                for (const auto &n : names)
                    known += (known.empty() ? "" : ", ") + n;
                throw InputError("--param", key,
                                 "unknown parameter of " + planner.getName() + " (known: " + known + ")");
            }
            bool ok = false;
            try
            {
                ok = params.setParam(key, value);
            }
            catch (const std::exception &e)  // OMPL throws on values it cannot parse
            {
                ok = false;
            }
            if (!ok)
                throw InputError("--param", key, "rejected value '" + value + "' for " + planner.getName());
        }
    }
}  // namespace ompl_scope
