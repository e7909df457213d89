#include "harness/RunOutputs.h"

#include "ompl_scope/util/AtomicFile.h"

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

namespace ompl_scope
{
    namespace
    {
        std::string num(double v)
        {
            if (!std::isfinite(v))
                return "null";
            char b[64];
            std::snprintf(b, sizeof b, "%.6g", v);
            return b;
        }
        std::string str(const std::string &s)
        {
            std::string o = "\"";
            for (char c : s)
            {
                if (c == '"' || c == '\\')
                    o += '\\';
                o += c;
            }
            return o + "\"";
        }
        std::string stats(const SeriesStats &s, bool full)
        {
            std::string o = "{\"mean\": " + num(s.mean);
            if (full)
                o += ", \"std\": " + num(s.std) + ", \"p50\": " + num(s.p50);
            return o + ", \"p95\": " + num(s.p95) + ", \"max\": " + num(s.max) + "}";
        }
    }  // namespace

    void writeTopDown(std::ostream &os, const ExplorationMap &map)
    {
        // Columns over the task box's height band: occupied if any cell is, else free if any is.
        const GridGeometry &g = map.geometry();
        const CellBox &tb = map.taskCells();
        os << "P5\n" << g.dims.x() << ' ' << g.dims.y() << "\n255\n";
        for (int y = g.dims.y() - 1; y >= 0; --y)
            for (int x = 0; x < g.dims.x(); ++x)
            {
                unsigned char v = 128;
                for (int z = tb.min.z(); z <= tb.max.z(); ++z)
                {
                    const Voxel s = map.state(Cell(x, y, z));
                    if (s == Voxel::Occupied)
                    {
                        v = 0;
                        break;
                    }
                    if (s == Voxel::Free)
                        v = 255;
                }
                os.put((char)v);
            }
    }

    std::string summaryJson(const RunInfo &info, const ExplorationResult &r)
    {
        std::ostringstream o;
        o << "{\n";
        o << "  \"problem\": " << str(info.problem) << ",\n";
        o << "  \"planner\": " << str(info.planner) << ",\n";
        o << "  \"seed\": " << info.seed << ",\n";
        o << "  \"deterministic\": " << (info.deterministic ? "true" : "false") << ",\n";
        o << "  \"completed\": " << (r.completed ? "true" : "false") << ",\n";
        o << "  \"terminated_by\": " << str(r.terminated_by) << ",\n";
        o << "  \"exploration_time_s\": " << num(r.exploration_time_s) << ",\n";
        o << "  \"path_length_m\": " << num(r.path_length_m) << ",\n";
        o << "  \"mean_speed_mps\": " << num(r.meanSpeed()) << ",\n";
        o << "  \"coverage_m3\": " << num(r.coverage_m3) << ",\n";
        o << "  \"task_box_volume_m3\": " << num(r.task_box_volume_m3) << ",\n";
        o << "  \"iterations\": " << r.iterations << ",\n";
        o << "  \"planning_ms\": " << stats(SeriesStats::of(r.planning_ms), true) << ",\n";
        // Keep answers are cheap: the iterations that planned anew, separately.
        o << "  \"replans\": " << r.replan_ms.size() << ",\n";
        o << "  \"replan_ms\": " << stats(SeriesStats::of(r.replan_ms), true) << ",\n";
        o << "  \"total_ms\": " << stats(SeriesStats::of(r.total_ms), false) << ",\n";
        o << "  \"stage_ms\": {";
        bool first = true;
        for (const auto &kv : r.stage_ms)
        {
            // Mean over the iterations of the run (a stage that ran in fewer counts as 0 in the others).
            o << (first ? "" : ", ") << str(kv.first) << ": "
              << num(r.iterations ? kv.second.first / r.iterations : 0.0);
            first = false;
        }
        o << "},\n";
        o << "  \"stage_runs\": {";
        first = true;
        for (const auto &kv : r.stage_ms)
        {
            o << (first ? "" : ", ") << str(kv.first) << ": " << kv.second.second;
            first = false;
        }
        o << "},\n";
        o << "  \"perception_ms\": {";
        first = true;
        for (const auto &kv : r.perception_ms)
        {
            o << (first ? "" : ", ") << str(kv.first) << ": " << num(r.frames ? kv.second / r.frames : 0.0);
            first = false;
        }
        o << "},\n";
        o << "  \"frames\": " << r.frames << ",\n";
        o << "  \"collisions\": " << r.collisions << ",\n";
        o << "  \"failed_goals\": " << r.failed_goals << ",\n";
        o << "  \"blocked_paths\": " << r.blocked_paths << ",\n";
        o << "  \"brakes\": " << r.brakes << ",\n";
        o << "  \"path_brakes\": " << r.path_brakes << ",\n";
        o << "  \"frontier_cells_left\": " << r.frontier_cells_left << ",\n";
        o << "  \"frontier_clusters_left\": " << r.frontier_clusters_left << ",\n";
        o << "  \"loiters\": " << r.loiters << ",\n";
        o << "  \"alternations\": " << r.alternations << ",\n";
        o << "  \"spins\": " << r.spins << ",\n";
        o << "  \"wall_time_s\": " << num(r.wall_time_s) << ",\n";
        o << "  \"realtime_factor\": " << num(r.wall_time_s > 0 ? r.exploration_time_s / r.wall_time_s : 0) << ",\n";
        o << "  \"peak_rss_mb\": " << num(r.peak_rss_mb) << "\n";
        o << "}\n";
        return o.str();
    }

    void writeRunOutputs(const std::string &dir, const RunInfo &info, const ExplorationResult &r, const Simulator &sim,
                         const ExplorationPlanner &planner)
    {
        std::filesystem::create_directories(dir);
        writeFileAtomically(dir + "/trajectory.csv",
                            [&](std::ostream &os)
                            {
                                os << "t,x,y,z,yaw,vx,vy,vz\n" << std::fixed << std::setprecision(4);
                                for (const auto &s : r.trajectory)
                                    os << s.t << ',' << s.p.x() << ',' << s.p.y() << ',' << s.p.z() << ',' << s.yaw
                                       << ',' << s.v.x() << ',' << s.v.y() << ',' << s.v.z() << '\n';
                            });
        writeFileAtomically(dir + "/coverage.csv",
                            [&](std::ostream &os)
                            {
                                os << "t,coverage_m3\n" << std::fixed << std::setprecision(4);
                                for (const auto &c : r.coverage)
                                    os << c.first << ',' << c.second << '\n';
                            });
        writeFileAtomically(
            dir + "/goals.csv",
            [&](std::ostream &os)
            {
                os << "t,x,y,z,yaw,built,path_m,hint,passes,stop\n" << std::fixed << std::setprecision(4);
                for (const auto &g : r.goals)
                {
                    // Why a built trajectory stops at its goal: its yaw, or no free tail.
                    const char *stop = !g.built || g.passes ? "-" : (g.yaw_late ? "yaw_late" : "no_tail");
                    os << g.t << ',' << g.p.x() << ',' << g.p.y() << ',' << g.p.z() << ',' << g.yaw << ','
                       << (g.built ? 1 : 0) << ',' << g.path_m << ',' << g.hint << ',' << (g.passes ? 1 : 0) << ','
                       << stop << '\n';
                }
            });
        sim.mirror().writeBinary(dir + "/map.bt");
        writeFileAtomically(dir + "/map_topdown.pgm", [&](std::ostream &os) { writeTopDown(os, sim.map()); });
        planner.writeOutputs(dir);
        // The summary goes last: its presence marks a finished run.
        writeFileAtomically(dir + "/summary.json", [&](std::ostream &os) { os << summaryJson(info, r); });
    }
}  // namespace ompl_scope
