/* ompl_scope: planners by name, for the executables, ompl::tools::Benchmark and users. */
#pragma once

#include <ompl/base/Planner.h>

#include <map>
#include <string>
#include <vector>

namespace ompl_scope
{
    /** \brief Name -> ompl::base::PlannerAllocator. builtin() lists this library's planners; a
        user copies it and add()s their own. A value type, not a global. */
    class PlannerRegistry
    {
    public:
        /** \brief The planners shipped with ompl_scope. */
        static PlannerRegistry builtin();
        /** \brief Adds (or replaces) a planner. */
        void add(const std::string &name, ompl::base::PlannerAllocator alloc) { allocs_[name] = std::move(alloc); }
        /** \brief True when name is registered. */
        bool has(const std::string &name) const { return allocs_.count(name) != 0; }
        /** \brief Allocator of name; throws InputError("<planner>", name, ...) listing the known names. */
        const ompl::base::PlannerAllocator &allocator(const std::string &name) const;
        /** \brief New planner of name on si. */
        ompl::base::PlannerPtr allocate(const std::string &name, const ompl::base::SpaceInformationPtr &si) const
        {
            return allocator(name)(si);
        }
        /** \brief Registered names, sorted. */
        std::vector<std::string> names() const;

    private:
        std::map<std::string, ompl::base::PlannerAllocator> allocs_;
    };

    /** \brief Sets "key=value" parameters on a planner; an unknown key or a rejected value is an
        InputError naming the key and the planner's parameters. */
    void applyPlannerParams(ompl::base::Planner &planner, const std::vector<std::string> &assignments);
}  // namespace ompl_scope
