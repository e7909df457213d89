/* ompl_scope: FUEL's shared settings as OMPL planner parameters. */
#include "ompl_scope/planners/fuel/FuelSettings.h"

#include <functional>
#include <string>

namespace ompl_scope
{
    namespace
    {
        template <typename T, typename S, typename G>
        void declare(ompl::base::ParamSet &ps, FuelSettings *s, const std::string &name, S set, G get,
                     const std::string &range)
        {
            ps.declareParam<T>(
                name, [s, set](T v) { (s->*set)(v); }, [s, get] { return (s->*get)(); });
            ps[name].setRangeSuggestion(range);
        }
    }  // namespace

    void FuelSettings::declareFuelSettings(ompl::base::ParamSet &ps)
    {
        using F = FuelSettings;
        declare<double>(ps, this, "w_dir", &F::setDirectionWeight, &F::getDirectionWeight, "0.0:0.1:10.0");
        declare<double>(ps, this, "min_candidate_dist", &F::setMinCandidateDistance, &F::getMinCandidateDistance,
                        "0.0:0.05:3.0");
        declare<int>(ps, this, "refined_num", &F::setRefinedNum, &F::getRefinedNum, "1:1:20");
        declare<double>(ps, this, "refined_radius", &F::setRefinedRadius, &F::getRefinedRadius, "0.0:0.5:30.0");
        declare<int>(ps, this, "top_view_num", &F::setTopViewNum, &F::getTopViewNum, "1:1:50");
        declare<double>(ps, this, "max_decay", &F::setMaxDecay, &F::getMaxDecay, "0.0:0.05:1.0");
        declare<double>(ps, this, "periodic_replan", &F::setPeriodicReplan, &F::getPeriodicReplan, "0.1:0.1:10.0");
        declare<double>(ps, this, "covered_fraction", &F::setCoveredFraction, &F::getCoveredFraction, "0.0:0.05:1.0");
        declare<double>(ps, this, "astar_step", &F::setAstarStep, &F::getAstarStep, "0.1:0.1:1.0");
        declare<int>(ps, this, "astar_expansions", &F::setAstarExpansions, &F::getAstarExpansions, "10:10:1000000");
        declare<double>(ps, this, "astar_weight", &F::setAstarWeight, &F::getAstarWeight, "1.0:1.0:100000.0");
        declare<double>(ps, this, "cost_yaw_rate", &F::setCostYawRate, &F::getCostYawRate, "0.0:0.05:6.3");
    }
}  // namespace ompl_scope
