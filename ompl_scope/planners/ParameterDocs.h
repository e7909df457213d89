/* ompl_scope: what each planner parameter means, in one place, and the parameter table made from it. */
#pragma once

#include "ompl_scope/planners/Registry.h"

#include <string>
#include <vector>

namespace ompl_scope
{
    /** \brief The meaning of parameter param of the planner registered as planner (its own entry
        first, then the one shared by every planner declaring param); empty when there is none. */
    std::string parameterMeaning(const std::string &planner, const std::string &param);

    /** \brief A Markdown table per planner of registry: every declared parameter with its default
        (the value after construction), OMPL's range suggestion and its meaning. Parameters without
        a meaning are appended to missing (when given) and shown as "?". */
    std::string parameterTable(const PlannerRegistry &registry, std::vector<std::string> *missing = nullptr);

    /** \brief A SCOPE parameter the paper names without giving its value. */
    struct PaperParameter
    {
        /** \brief The declared parameter's name. */
        std::string name;
        /** \brief The paper's symbol ("-" when the paper has none). */
        std::string symbol;
        /** \brief Why the default has the value it has. */
        std::string reason;
    };

    /** \brief SCOPE's parameters that the paper leaves unstated, with the reasons for their values. */
    const std::vector<PaperParameter> &scopePaperParameters();

    /** \brief A Markdown table of scopePaperParameters() with the defaults of the planner registered
        as "scope" in registry and their meanings. */
    std::string scopeParameterTable(const PlannerRegistry &registry);
}  // namespace ompl_scope
