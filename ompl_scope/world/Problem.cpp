/* ompl_scope: problem files: strict YAML reading and validation. */
#include "ompl_scope/world/Problem.h"
#include "ompl_scope/util/Angle.h"
#include "ompl_scope/util/Error.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

namespace ompl_scope
{
    namespace
    {
        namespace fs = std::filesystem;

        /** Typed access to one problem file; every error names the file and the dotted key path. */
        class Reader
        {
        public:
            explicit Reader(std::string file) : file_(std::move(file)) {}

            [[noreturn]] void fail(const std::string &key, const std::string &msg) const
            {
                throw InputError(file_, key, msg);
            }

            /** Rejects keys outside allowed (typos must not silently fall back to defaults). */
            void keys(const YAML::Node &n, const std::string &at, const std::set<std::string> &allowed) const
            {
                if (!n.IsMap())
                    fail(at.empty() ? "<root>" : at, "expected a mapping");
                for (const auto &kv : n)
                {
                    std::string k = kv.first.Scalar();
                    if (allowed.count(k) == 0)
                    {
                        std::string list;
                        for (const auto &a : allowed)
                            list += (list.empty() ? "" : ", ") + a;
                        fail(join(at, k), "unknown key (expected one of " + list + ")");
                    }
                }
            }

            /** A key given twice anywhere in the document is an error: yaml-cpp keeps both and a
                lookup silently takes one of them. */
            void unique(const YAML::Node &n, const std::string &at) const
            {
                if (n.IsSequence())
                    for (std::size_t i = 0; i < n.size(); ++i)
                        unique(n[i], at + "[" + std::to_string(i) + "]");
                if (!n.IsMap())
                    return;
                std::set<std::string> seen;
                for (const auto &kv : n)
                {
                    const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<complex key>");
                    if (!seen.insert(k).second)
                        fail(join(at, k), "given twice");
                    unique(kv.second, join(at, k));
                }
            }

            static std::string join(const std::string &at, const std::string &k)
            {
                return at.empty() ? k : at + "." + k;
            }

            double number(const YAML::Node &n, const std::string &key) const
            {
                if (!n.IsScalar())
                    fail(key, "expected a number");
                double v;
                try
                {
                    v = n.as<double>();
                }
                catch (const YAML::Exception &)
                {
                    fail(key, "expected a number, got '" + n.Scalar() + "'");
                }
                if (!std::isfinite(v))
                    fail(key, "expected a finite number, got '" + n.Scalar() + "'");
                return v;
            }

            long long integer(const YAML::Node &n, const std::string &key) const
            {
                double v = number(n, key);
                if (std::floor(v) != v || std::abs(v) > 9e15)
                    fail(key, "expected a whole number, got '" + n.Scalar() + "'");
                return (long long)v;
            }

            std::string text(const YAML::Node &n, const std::string &key) const
            {
                if (!n.IsScalar() || n.Scalar().empty())
                    fail(key, "expected a non-empty string");
                return n.Scalar();
            }

            Eigen::Vector3d vec3(const YAML::Node &n, const std::string &key) const
            {
                if (!n.IsSequence() || n.size() != 3)
                    fail(key, "expected a list of 3 numbers [x, y, z]");
                return {number(n[0], key + "[0]"), number(n[1], key + "[1]"), number(n[2], key + "[2]")};
            }

            Box3 box(const YAML::Node &n, const std::string &key) const
            {
                keys(n, key, {"min", "max"});
                for (const char *k : {"min", "max"})
                    if (!n[k])
                        fail(join(key, k), "missing");
                Box3 b{vec3(n["min"], key + ".min"), vec3(n["max"], key + ".max")};
                if (!b.valid())
                    fail(key, "empty or inverted box (max must exceed min on every axis)");
                return b;
            }

            /** Reads key from n into out when present; range [lo, hi] with open or closed ends. */
            void optional(const YAML::Node &n, const std::string &at, const char *k, double &out, double lo, double hi,
                          bool openLo = false, bool openHi = false) const
            {
                if (!n[k])
                    return;
                double v = number(n[k], join(at, k));
                if ((openLo ? v <= lo : v < lo) || (openHi ? v >= hi : v > hi))
                {
                    std::ostringstream s;
                    s << "must be in " << (openLo ? "(" : "[") << lo << ", " << hi << (openHi ? ")" : "]") << ", got "
                      << v;
                    fail(join(at, k), s.str());
                }
                out = v;
            }

            const std::string &file() const { return file_; }

        private:
            std::string file_;
        };

        /** mapsDir, else $OMPL_SCOPE_MAPS, else the problem file's folder. */
        std::string resolve(const std::string &name, const std::string &mapsDir, const std::string &problemPath)
        {
            fs::path p(name);
            if (p.is_absolute())
                return p.string();
            const char *env = std::getenv("OMPL_SCOPE_MAPS");
            fs::path base = !mapsDir.empty()         ? fs::path(mapsDir) :
                            (env != nullptr && *env) ? fs::path(env) :
                                                       fs::path(problemPath).parent_path();
            return (base / p).lexically_normal().string();
        }

        std::string lowerExtension(const std::string &path)
        {
            std::string e = fs::path(path).extension().string();
            for (char &c : e)
                c = (char)std::tolower((unsigned char)c);
            return e;
        }

        void readScene(const Reader &r, const YAML::Node &n, Problem &pb, const std::string &mapsDir)
        {
            r.keys(n, "scene", {"file", "epee_config", "inflate", "generator", "seed", "params"});
            SceneSource &s = pb.scene;
            if (bool(n["file"]) == bool(n["generator"]))
                r.fail("scene", "give exactly one of scene.file and scene.generator");
            auto existing = [&](const char *k)
            {
                std::string path = resolve(r.text(n[k], std::string("scene.") + k), mapsDir, pb.path);
                std::error_code ec;
                if (!fs::is_regular_file(path, ec))
                    r.fail(std::string("scene.") + k,
                           "not found: " + path + " (give --maps DIR or set OMPL_SCOPE_MAPS)");
                return path;
            };
            if (n["file"])
            {
                s.file = existing("file");
                std::string ext = lowerExtension(s.file);
                if (ext != ".stl" && ext != ".pcd" && ext != ".bt" && ext != ".ot")
                    r.fail("scene.file", "unsupported file type '" + ext + "' (expected .stl, .pcd, .bt or .ot)");
                for (const char *k : {"seed", "params"})
                    if (n[k])
                        r.fail(std::string("scene.") + k, "only valid with scene.generator");
            }
            else
            {
                s.generator = r.text(n["generator"], "scene.generator");
                std::map<std::string, double> known;
                try
                {
                    known = generatorDefaults(s.generator);
                }
                catch (const InputError &)
                {
                    r.fail("scene.generator",
                           "unknown generator '" + s.generator +
                               "' (expected office, maze, tunnel, two_floor, three_storey, atrium or ramp)");
                }
                if (n["seed"])
                {
                    long long seed = r.integer(n["seed"], "scene.seed");
                    if (seed < 0 || seed > 4294967295LL)
                        r.fail("scene.seed", "must be in [0, 4294967295]");
                    s.seed = (std::uint32_t)seed;
                }
                if (n["params"])
                {
                    const YAML::Node &pn = n["params"];
                    std::set<std::string> allowed;
                    for (const auto &kv : known)
                        allowed.insert(kv.first);
                    r.keys(pn, "scene.params", allowed);
                    for (const auto &kv : pn)
                        s.params[kv.first.Scalar()] = r.number(kv.second, "scene.params." + kv.first.Scalar());
                }
            }
            if (n["epee_config"])
                s.epee_config = existing("epee_config");
            if (n["inflate"])
            {
                long long v = r.integer(n["inflate"], "scene.inflate");
                if (v < 0 || v > 10)
                    r.fail("scene.inflate", "must be a whole number of cells in [0, 10]");
                s.inflate = (int)v;
            }
        }
    }  // namespace

    Problem loadProblem(const std::string &path, const std::string &mapsDir)
    {
        Reader r(path);
        YAML::Node root;
        try
        {
            root = YAML::LoadFile(path);
        }
        catch (const YAML::BadFile &)
        {
            throw InputError(path, "", "cannot open the problem file");
        }
        catch (const YAML::Exception &e)
        {
            throw InputError(path, "line " + std::to_string(e.mark.line + 1), "YAML syntax error: " + e.msg);
        }
        r.unique(root, "");
        r.keys(root, "",
               {"name", "scene", "map_bounds", "task_box", "start", "resolution", "sensor", "vehicle", "time_limit"});
        for (const char *k : {"scene", "map_bounds", "task_box", "start", "resolution"})
            if (!root[k])
                r.fail(k, "missing (required)");
        Problem pb;
        pb.path = path;
        pb.name = root["name"] ? r.text(root["name"], "name") : fs::path(path).stem().string();
        pb.map_bounds = r.box(root["map_bounds"], "map_bounds");
        pb.task_box = r.box(root["task_box"], "task_box");
        if (!pb.map_bounds.contains(pb.task_box.min) || !pb.map_bounds.contains(pb.task_box.max))
            r.fail("task_box", "must lie inside map_bounds");
        pb.resolution = r.number(root["resolution"], "resolution");
        if (pb.resolution <= 0 || pb.resolution > 5.0)
            r.fail("resolution", "must be in (0, 5] m");
        Eigen::Vector3d cells = (pb.map_bounds.max - pb.map_bounds.min) / pb.resolution;
        if (cells.prod() > 2e9)
            r.fail("resolution", "too fine for map_bounds: more than 2e9 cells");

        const YAML::Node st = root["start"];
        r.keys(st, "start", {"position", "yaw"});
        if (!st["position"])
            r.fail("start.position", "missing (required)");
        pb.start = r.vec3(st["position"], "start.position");
        if (!pb.map_bounds.contains(pb.start))
            r.fail("start.position", "outside map_bounds");
        if (st["yaw"])
            pb.start_yaw = wrapYaw(r.number(st["yaw"], "start.yaw"));

        if (const YAML::Node s = root["sensor"])
        {
            r.keys(s, "sensor",
                   {"hfov_deg", "vfov_deg", "range", "rate_hz", "width", "height", "noise_sigma", "noise_sigma_per_m",
                    "dropout", "pose_jitter"});
            SensorConfig &c = pb.sensor;
            r.optional(s, "sensor", "hfov_deg", c.hfov_deg, 0, 180, true, true);
            r.optional(s, "sensor", "vfov_deg", c.vfov_deg, 0, 180, true, true);
            r.optional(s, "sensor", "range", c.range, 0, 1e3, true);
            r.optional(s, "sensor", "rate_hz", c.rate_hz, 0, 1e3, true);
            for (const char *k : {"width", "height"})
                if (s[k])
                {
                    long long v = r.integer(s[k], std::string("sensor.") + k);
                    if (v < 1 || v > 10000)
                        r.fail(std::string("sensor.") + k, "must be a whole number of rays in [1, 10000]");
                    (std::string(k) == "width" ? c.width : c.height) = (int)v;
                }
            r.optional(s, "sensor", "noise_sigma", c.noise_sigma, 0, 10);
            r.optional(s, "sensor", "noise_sigma_per_m", c.noise_sigma_per_m, 0, 10);
            r.optional(s, "sensor", "dropout", c.dropout, 0, 1, false, true);
            r.optional(s, "sensor", "pose_jitter", c.pose_jitter, 0, 10);
        }
        if (const YAML::Node v = root["vehicle"])
        {
            r.keys(v, "vehicle", {"radius", "v_max", "a_max", "yaw_rate_max"});
            VehicleLimits &l = pb.vehicle;
            r.optional(v, "vehicle", "radius", l.radius, 0, 10, true);
            r.optional(v, "vehicle", "v_max", l.v_max, 0, 100, true);
            r.optional(v, "vehicle", "a_max", l.a_max, 0, 100, true);
            r.optional(v, "vehicle", "yaw_rate_max", l.yaw_rate_max, 0, 100, true);
        }
        r.optional(root, "", "time_limit", pb.time_limit, 0, 1e7, true);

        readScene(r, root["scene"], pb, mapsDir);
        if (!pb.scene.generator.empty())
        {
            // Check the generator's ranges and that its scene fits the map now, not at build time.
            try
            {
                Box3 e = generatorExtent(pb.scene.generator, pb.scene.params);
                if (!pb.map_bounds.contains(e.min) || !pb.map_bounds.contains(e.max))
                {
                    std::ostringstream s;
                    s << "the " << pb.scene.generator << " scene occupies [" << e.min.transpose() << "] .. ["
                      << e.max.transpose() << "], which does not fit inside map_bounds";
                    r.fail("map_bounds", s.str());
                }
            }
            catch (const InputError &e)
            {
                if (e.file() != "<api>")
                    throw;
                std::string msg = e.what(), prefix = "<api>: " + e.field() + ": ";
                if (msg.compare(0, prefix.size(), prefix) == 0)
                    msg = msg.substr(prefix.size());
                r.fail("scene.params." + e.field(), msg);
            }
        }
        return pb;
    }
}  // namespace ompl_scope
