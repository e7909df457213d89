/* ompl_scope: the OMPL face of an exploration planner: solve() runs the closed loop. */
#pragma once

#include "ompl_scope/planners/ExplorationResult.h"
#include "ompl_scope/planners/PlanningContext.h"

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

#include <atomic>
#include <memory>

namespace ompl_scope
{
    class ExplorationPlanner;

    /** \brief Runs the sense-map-plan-fly loop for a planner (the simulator implements it). */
    class ExplorationLoop
    {
    public:
        virtual ~ExplorationLoop() = default;
        /** \brief One full exploration run from a fresh map; stops when ptc fires. */
        virtual ExplorationResult run(ExplorationPlanner &planner,
                                      const ompl::base::PlannerTerminationCondition &ptc) = 0;
    };

    /** \brief SpaceInformation that knows the exploration loop, so that any allocator(si), such as
        ompl::tools::Benchmark's, yields a planner that can run. */
    class ExplorationSpaceInformation : public ompl::base::SpaceInformation
    {
    public:
        /** \brief Space information on space. */
        explicit ExplorationSpaceInformation(const ompl::base::StateSpacePtr &space) : SpaceInformation(space) {}
        /** \brief Sets the loop planners run in. */
        void setLoop(std::shared_ptr<ExplorationLoop> loop) { loop_ = std::move(loop); }
        /** \brief The loop (nullptr until set). */
        const std::shared_ptr<ExplorationLoop> &loop() const { return loop_; }

    private:
        std::shared_ptr<ExplorationLoop> loop_;
    };

    /** \brief Base of every exploration planner. solve(ptc) runs the closed loop of the
        ExplorationSpaceInformation, then adds the flown path as the solution: exact when the
        exploration completed, approximate when it was cut short. Derived classes implement plan()
        (one iteration) and declare their parameters. */
    class ExplorationPlanner : public ompl::base::Planner
    {
    public:
        /** \brief Planner on si (must be an ExplorationSpaceInformation to solve). */
        ExplorationPlanner(const ompl::base::SpaceInformationPtr &si, const std::string &name);

        /** \brief Runs one exploration; see class comment. */
        ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
        /** \brief Forgets the last run. */
        void clear() override;
        /** \brief The flown path as vertices and edges. */
        void getPlannerData(ompl::base::PlannerData &data) const override;

        /** \brief Called by the loop at the start of each run: drop all per-run state. */
        virtual void resetExploration() {}
        /** \brief One planning iteration. */
        virtual PlanResult plan(const PlanningContext &ctx) = 0;
        /** \brief True when the planner reads PlanningContext::esdf. */
        virtual bool needsEsdf() const { return false; }
        /** \brief Extra files the planner writes into a run's output folder (e.g. skeleton.graphml). */
        virtual void writeOutputs(const std::string & /*dir*/) const {}

        /** \brief Replan at least this often (s). */
        void setReplanPeriod(double s) { replanPeriod_ = s; }
        /** \brief Replan period (s). */
        double getReplanPeriod() const { return replanPeriod_; }
        /** \brief Replan when the current trajectory has less than this left (s). */
        void setReplanBeforeEnd(double s) { replanBeforeEnd_ = s; }
        /** \brief Replan-before-end time (s). */
        double getReplanBeforeEnd() const { return replanBeforeEnd_; }

        /** \brief Result of the last run. */
        const ExplorationResult &lastResult() const { return result_; }
        /** \brief Called by the loop while it runs (read by Benchmark's progress thread). */
        void reportProgress(double coverage, double time)
        {
            coverage_.store(coverage);
            simTime_.store(time);
        }

    protected:
        /** \brief Replan period (s). */
        double replanPeriod_{0.5};
        /** \brief Replan-before-end time (s). */
        double replanBeforeEnd_{0.5};
        /** \brief Last run's result. */
        ExplorationResult result_;

    private:
        std::atomic<double> coverage_{0.0};
        std::atomic<double> simTime_{0.0};
    };
}  // namespace ompl_scope
