#include "harness/ReplayWriter.h"

#include "harness/ReplayEncoding.h"
#include "ompl_scope/util/AtomicFile.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace ompl_scope
{
    namespace harness
    {
        namespace
        {
            std::int64_t q(double v, double scale)
            {
                return std::isfinite(v) ? (std::int64_t)std::llround(v * scale) : 0;
            }

            std::string num(double v)
            {
                if (!std::isfinite(v))
                    return "null";
                char b[64];
                std::snprintf(b, sizeof b, "%.9g", v);
                return b;
            }

            std::string vec(const Eigen::Vector3d &v)
            {
                return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
            }

            /** Occupied truth cells with a free face neighbour inside the task box, as map cell indices:
                the faces the flight can see (a slab's underside and the walls above the box are
                left out, which the page would otherwise draw through the floor and the section). */
            std::vector<std::uint32_t> truthSurface(const TruthGrid &truth, const GridGeometry &g, const Box3 &box)
            {
                const GridGeometry &tg = truth.geometry();
                const auto &occ = truth.data();
                const bool same = tg.dims == g.dims && (tg.origin - g.origin).norm() < 1e-9 && tg.res == g.res;
                std::vector<std::uint32_t> out;
                const Cell d[6] = {Cell(1, 0, 0),  Cell(-1, 0, 0), Cell(0, 1, 0),
                                   Cell(0, -1, 0), Cell(0, 0, 1),  Cell(0, 0, -1)};
                for (std::size_t i = 0; i < occ.size(); ++i)
                {
                    if (!occ[i])
                        continue;
                    const Cell c = tg.cellOfIndex(i);
                    bool surface = false;
                    for (const Cell &k : d)
                        surface = surface || (!truth.occupied(c + k) && box.contains(tg.center(c + k)));
                    if (!surface)
                        continue;
                    const Cell m = same ? c : g.cellOf(tg.center(c));
                    if (g.inside(m))
                        out.push_back((std::uint32_t)g.index(m));
                }
                std::sort(out.begin(), out.end());
                out.erase(std::unique(out.begin(), out.end()), out.end());
                return out;
            }

            void encodeGraph(ByteWriter &w, const ReplayGraph &gr)
            {
                // Nodes in cell order (a compact gap code); edges and tags follow the new order.
                std::vector<std::uint32_t> order(gr.nodes.size()), rank(gr.nodes.size());
                std::iota(order.begin(), order.end(), 0u);
                std::sort(order.begin(), order.end(), [&](auto a, auto b) { return gr.nodes[a] < gr.nodes[b]; });
                std::vector<std::uint32_t> sorted;
                for (std::uint32_t k = 0; k < order.size(); ++k)
                {
                    rank[order[k]] = k;
                    sorted.push_back(gr.nodes[order[k]]);
                }
                w.u(gr.frame);
                w.u((std::uint64_t)std::max(0, gr.iteration));
                w.indexSet(sorted);
                for (std::uint32_t k : order)
                    w.u(gr.tags[k]);
                std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
                for (const auto &e : gr.edges)
                    edges.emplace_back(std::min(rank[e.first], rank[e.second]),
                                       std::max(rank[e.first], rank[e.second]));
                std::sort(edges.begin(), edges.end());
                w.u(edges.size());
                std::uint32_t prev = 0;
                for (const auto &e : edges)
                {
                    w.u(e.first - prev);
                    w.u(e.second - e.first);
                    prev = e.first;
                }
                w.u(gr.s_iso.size());
                for (std::size_t k = 0; k < gr.s_iso.size(); ++k)
                {
                    w.u((std::uint64_t)std::max(0, gr.n_ext[k]));
                    w.u((std::uint64_t)std::max<std::int64_t>(0, q(gr.s_iso[k], 1e4)));
                }
            }

            std::string readAll(const std::string &path, const char *what)
            {
                std::ifstream in(path, std::ios::binary);
                if (!in)
                    throw std::runtime_error(std::string("replay: cannot read ") + path + " (" + what + ")");
                std::stringstream ss;
                ss << in.rdbuf();
                return ss.str();
            }

            std::string envOr(const char *name, const std::string &fallback)
            {
                const char *v = std::getenv(name);
                return v && *v ? v : fallback;
            }

            /** Inlined script text that cannot end its script element early: "</script" and "<!--"
                (which could start the HTML parser's escaped states) occur in strings only, where
                a backslash before '/' or '!' means the same. */
            std::string scriptSafe(std::string js)
            {
                for (std::size_t p = 0; (p = js.find('<', p)) != std::string::npos; ++p)
                {
                    std::string next = js.substr(p + 1, 7);
                    std::transform(next.begin(), next.end(), next.begin(),
                                   [](unsigned char c) { return std::tolower(c); });
                    if (next == "/script" || next.rfind("!--", 0) == 0)
                        js.insert(p + 1, "\\");
                }
                return js;
            }
        }  // namespace

        std::string encodeReplay(const ExplorationResult &r, const Simulator &sim, const ReplayRecorder &rec)
        {
            ByteWriter w;
            w.u(2);  // format version
            w.indexSet(truthSurface(*sim.scene().truth, sim.map().geometry(), sim.problem().task_box));
            const std::size_t n = std::min(rec.frames().size(), r.trajectory.size());
            w.u(n);
            for (std::size_t i = 0; i < n; ++i)
            {
                w.indexSet(rec.frames()[i].added);
                w.indexSet(rec.frames()[i].removed);
            }
            std::int64_t pt = 0, px = 0, py = 0, pz = 0, pc = 0;
            for (std::size_t i = 0; i < n; ++i)
            {
                const FlownSample &s = r.trajectory[i];
                const std::int64_t t = q(s.t, 1e3), x = q(s.p.x(), 1e3), y = q(s.p.y(), 1e3), z = q(s.p.z(), 1e3);
                w.s(t - pt);
                w.s(x - px);
                w.s(y - py);
                w.s(z - pz);
                w.s(q(std::remainder(s.yaw, 2 * M_PI), 1e3));
                w.u((std::uint64_t)q(s.v.norm(), 1e3));
                pt = t, px = x, py = y, pz = z;
            }
            for (std::size_t i = 0; i < n; ++i)
            {
                const std::int64_t c = i < r.coverage.size() ? q(r.coverage[i].second, 1e3) : pc;
                w.s(c - pc);
                pc = c;
            }
            w.u(r.goals.size());
            for (const GoalRecord &g : r.goals)
            {
                w.s(q(g.t, 1e3));
                w.s(q(g.p.x(), 1e3));
                w.s(q(g.p.y(), 1e3));
                w.s(q(g.p.z(), 1e3));
                w.s(q(std::remainder(g.yaw, 2 * M_PI), 1e3));
                w.u(g.built ? 1 : 0);
            }
            std::size_t graphs = 0;
            for (const auto &gr : rec.graphs())
                graphs += gr.frame < n ? 1 : 0;
            w.u(graphs);
            for (const auto &gr : rec.graphs())
                if (gr.frame < n)
                    encodeGraph(w, gr);
            return w.bytes();
        }

        std::string replayMetaJson(const RunInfo &info, const std::map<std::string, std::string> &params,
                                   const ExplorationResult &r, const Simulator &sim, double recordMs)
        {
            const Problem &p = sim.problem();
            const GridGeometry &g = sim.map().geometry();
            const auto s = scriptJsonString;
            std::ostringstream o;
            o << "{\"format\": 2, \"problem\": " << s(info.problem) << ", \"planner\": " << s(info.planner)
              << ", \"seed\": " << info.seed << ", \"deterministic\": " << (info.deterministic ? "true" : "false")
              << ", \"scene\": " << s(sim.scene().name) << ",\n \"params\": {";
            bool first = true;
            for (const auto &kv : params)
            {
                o << (first ? "" : ", ") << s(kv.first) << ": " << s(kv.second);
                first = false;
            }
            o << "},\n \"grid\": {\"origin\": " << vec(g.origin) << ", \"res\": " << num(g.res) << ", \"dims\": ["
              << g.dims.x() << ", " << g.dims.y() << ", " << g.dims.z()
              << "]},\n \"task_box\": {\"min\": " << vec(p.task_box.min) << ", \"max\": " << vec(p.task_box.max)
              << "}, \"start\": " << vec(p.start) << ",\n \"sensor\": {\"hfov_deg\": " << num(p.sensor.hfov_deg)
              << ", \"vfov_deg\": " << num(p.sensor.vfov_deg) << ", \"range\": " << num(p.sensor.range)
              << "}, \"vehicle_radius\": " << num(p.vehicle.radius)
              << ",\n \"result\": {\"completed\": " << (r.completed ? "true" : "false")
              << ", \"terminated_by\": " << s(r.terminated_by)
              << ", \"exploration_time_s\": " << num(r.exploration_time_s)
              << ", \"path_length_m\": " << num(r.path_length_m) << ", \"coverage_m3\": " << num(r.coverage_m3)
              << ", \"task_box_volume_m3\": " << num(r.task_box_volume_m3) << ", \"iterations\": " << r.iterations
              << ", \"collisions\": " << r.collisions << ", \"wall_time_s\": " << num(r.wall_time_s)
              << ", \"record_ms\": " << num(recordMs) << "}}";
            return o.str();
        }

        std::string fillTemplate(const std::string &tmpl, const std::map<std::string, std::string> &parts)
        {
            std::string out;
            std::map<std::string, int> used;
            std::size_t pos = 0;
            while (true)
            {
                const std::size_t a = tmpl.find("@@", pos);
                if (a == std::string::npos)
                    break;
                const std::size_t b = tmpl.find("@@", a + 2);
                if (b == std::string::npos)
                    throw std::runtime_error("replay template: unterminated @@ marker");
                const std::string name = tmpl.substr(a + 2, b - a - 2);
                const auto it = parts.find(name);
                if (it == parts.end())
                    throw std::runtime_error("replay template: unknown marker @@" + name + "@@");
                out.append(tmpl, pos, a - pos);
                out += it->second;
                ++used[name];
                pos = b + 2;
            }
            out.append(tmpl, pos, std::string::npos);
            for (const auto &kv : parts)
                if (used[kv.first] != 1)
                    throw std::runtime_error("replay template: marker @@" + kv.first + "@@ must appear once");
            return out;
        }

        ReplayAssets ReplayAssets::load()
        {
            const std::string dir =
                envOr("OMPL_SCOPE_REPLAY_DIR", std::string(OMPL_SCOPE_SOURCE_DIR) + "/benchmarks/replay");
            const std::string three = envOr("OMPL_SCOPE_THREE_DIR", "/usr/share/javascript/three");
            const char *pkg = "three.js r111: install the Debian package libjs-three (setup.sh), or pass --no-replay";
            ReplayAssets a;
            a.three = scriptSafe(readAll(three + "/three.min.js", pkg));
            a.orbit = scriptSafe(readAll(three + "/examples/js/controls/OrbitControls.js", pkg));
            a.app = scriptSafe(readAll(dir + "/replay.js", "the replay page's script"));
            a.page = readAll(dir + "/replay.html", "the replay page's template");
            return a;
        }

        ReplayStats writeReplay(const std::string &dir, const ReplayAssets &assets, const RunInfo &info,
                                const ExplorationResult &r, const Simulator &sim, const ExplorationPlanner &planner,
                                ReplayRecorder &rec)
        {
            const auto t0 = std::chrono::steady_clock::now();
            std::map<std::string, std::string> parts{
                {"THREE", assets.three}, {"ORBIT", assets.orbit}, {"APP", assets.app}};
            rec.finish();
            std::map<std::string, std::string> params;
            planner.params().getParams(params);
            const std::string raw = encodeReplay(r, sim, rec);
            ReplayStats st;
            st.rawBytes = raw.size();
            st.recordMs = rec.recordMs();
            parts["META"] = replayMetaJson(info, params, r, sim, rec.recordMs());
            parts["DATA"] = base64(zlibCompress(raw));
            parts["TITLE"] = htmlEscape(info.problem + " / " + info.planner + " / seed " + std::to_string(info.seed));
            const std::string page = fillTemplate(assets.page, parts);
            std::filesystem::create_directories(dir);
            writeFileAtomically(dir + "/replay.html", [&](std::ostream &os) { os << page; });
            st.bytes = page.size();
            st.writeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            return st;
        }

        void reportReplay(const std::string &tool, const ReplayStats &s, const ExplorationResult &r)
        {
            const double wallMs = r.wall_time_s * 1e3 + s.writeMs;
            std::fprintf(stderr,
                         "[%s] replay.html %.2f MB (body %.2f MB before compression); recording %.0f ms + writing "
                         "%.0f ms = %.2f %% of the run's %.1f s wall time\n",
                         tool.c_str(), s.bytes / 1e6, s.rawBytes / 1e6, s.recordMs, s.writeMs,
                         wallMs > 0 ? 100.0 * (s.recordMs + s.writeMs) / wallMs : 0.0, wallMs / 1e3);
        }
    }  // namespace harness
}  // namespace ompl_scope
