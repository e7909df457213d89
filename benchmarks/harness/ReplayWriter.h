/* ompl_scope harness: replay.html, one self-contained page (three.js inlined, data compressed
   inside) that replays a run in the browser from file://, and the study page index.html. */
#pragma once

#include "harness/ReplayRecorder.h"
#include "harness/RunOutputs.h"

#include <map>
#include <string>
#include <vector>

namespace ompl_scope
{
    namespace harness
    {
        /** \brief The binary body of a replay (before compression): format version; the truth's
            surface cells; per frame the occupied cells added and removed (delta-coded index sets);
            the trajectory (ms, mm, mrad, mm/s; positions delta-coded), the coverage (litres), the
            goals and the graph snapshots (with each region's N_ext and S_iso in 1e-4). benchmarks/replay/replay.js reads it back. */
        std::string encodeReplay(const ExplorationResult &r, const Simulator &sim, const ReplayRecorder &rec);

        /** \brief Metadata of a replay as JSON that is safe inside a script element (every string
            through scriptJsonString). */
        std::string replayMetaJson(const RunInfo &info, const std::map<std::string, std::string> &params,
                                   const ExplorationResult &r, const Simulator &sim, double recordMs);

        /** \brief The page: template with its @@NAME@@ markers replaced once each, in one pass
            (inserted text is never scanned again). Throws std::runtime_error naming a missing or
            unknown marker. */
        std::string fillTemplate(const std::string &tmpl, const std::map<std::string, std::string> &parts);

        /** \brief Sizes and costs of a written replay. */
        struct ReplayStats
        {
            /** \brief Bytes of replay.html. */
            std::size_t bytes{0};
            /** \brief Bytes of the binary body before compression. */
            std::size_t rawBytes{0};
            /** \brief Recording during the run (ms). */
            double recordMs{0};
            /** \brief Encoding, compressing and writing (ms). */
            double writeMs{0};
        };

        /** \brief The files a replay page is made of, read before a run so that a missing one stops
            it before it starts. */
        struct ReplayAssets
        {
            /** \brief three.min.js and OrbitControls.js of three.js r111 (script-safe). */
            std::string three, orbit;
            /** \brief The page's own script (script-safe) and template. */
            std::string app, page;
            /** \brief Reads the template and script from benchmarks/replay (or
                $OMPL_SCOPE_REPLAY_DIR) and three.js from the Debian package libjs-three
                (/usr/share/javascript/three, or $OMPL_SCOPE_THREE_DIR); throws std::runtime_error
                naming the file when one is missing. */
            static ReplayAssets load();
        };

        /** \brief Writes dir/replay.html atomically (after rec.finish()). */
        ReplayStats writeReplay(const std::string &dir, const ReplayAssets &assets, const RunInfo &info,
                                const ExplorationResult &r, const Simulator &sim, const ExplorationPlanner &planner,
                                ReplayRecorder &rec);

        /** \brief One line on stderr: the replay's size and the writer's share of the run's wall time. */
        void reportReplay(const std::string &tool, const ReplayStats &s, const ExplorationResult &r);

        /** \brief A run the study page links to. */
        struct StudyRun
        {
            /** \brief Problem. */
            std::string problem;
            /** \brief Planner label. */
            std::string label;
            /** \brief Run index. */
            int run{0};
            /** \brief Run folder relative to the study folder. */
            std::string relDir;
            /** \brief True when the folder holds replay.html. */
            bool hasReplay{false};
        };

        /** \brief index.html of a study: table.md as an HTML table, the figures (figures/\*.png) and
            a link to every run's replay; every string is escaped text. */
        std::string studyPageHtml(const std::string &title, const std::string &tableMarkdown,
                                  const std::vector<std::string> &figures, const std::vector<StudyRun> &runs);

        /** \brief Writes out/index.html (atomically) from out/table.md, out/figures and runs. */
        void writeStudyPage(const std::string &out, const std::vector<StudyRun> &runs);
    }  // namespace harness
}  // namespace ompl_scope
