#include "harness/OmplLog.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace ompl_scope
{
    namespace harness
    {
        namespace
        {
            struct Reader
            {
                std::istream &in;
                int lineNo{0};
                std::string next(const char *what)
                {
                    std::string l;
                    if (!std::getline(in, l))
                        throw std::runtime_error("OMPL log: unexpected end of file, expected " + std::string(what));
                    ++lineNo;
                    return l;
                }
                [[noreturn]] void fail(const std::string &msg) const
                {
                    throw std::runtime_error("OMPL log line " + std::to_string(lineNo) + ": " + msg);
                }
            };

            bool startsWith(const std::string &s, const std::string &p)
            {
                return s.compare(0, p.size(), p) == 0;
            }
            bool endsWith(const std::string &s, const std::string &p)
            {
                return s.size() >= p.size() && s.compare(s.size() - p.size(), p.size(), p) == 0;
            }
            std::string before(const std::string &s, const std::string &suffix)
            {
                return s.substr(0, s.size() - suffix.size());
            }
            std::size_t count(Reader &r, const std::string &line, const std::string &suffix)
            {
                if (!endsWith(line, suffix))
                    r.fail("expected '<N>" + suffix + "', got '" + line + "'");
                return std::stoul(before(line, suffix));
            }
            std::string block(Reader &r)
            {
                if (r.next("<<<|") != "<<<|")
                    r.fail("expected <<<|");
                std::string text;
                for (std::string l = r.next("|>>>"); l != "|>>>"; l = r.next("|>>>"))
                    text += l + "\n";
                return text;
            }
            std::pair<std::string, std::string> keyValue(Reader &r, const std::string &l)
            {
                const auto eq = l.find(" = ");
                if (eq == std::string::npos)
                    r.fail("expected 'name = value', got '" + l + "'");
                return {l.substr(0, eq), l.substr(eq + 3)};
            }
            std::vector<std::string> split(const std::string &s, const std::string &sep)
            {
                // Like the importer: split on sep, drop the last (empty) field.
                std::vector<std::string> out;
                std::size_t pos = 0;
                while (true)
                {
                    const auto n = s.find(sep, pos);
                    if (n == std::string::npos)
                        break;
                    out.push_back(s.substr(pos, n - pos));
                    pos = n + sep.size();
                }
                return out;
            }
        }  // namespace

        OmplLog parseLog(std::istream &in)
        {
            Reader r{in};
            OmplLog log;
            std::string l = r.next("version");
            if (l.find(" version") != std::string::npos)
            {
                log.versionLine = l;
                l = r.next("Experiment");
            }
            if (!startsWith(l, "Experiment "))
                r.fail("expected 'Experiment NAME'");
            log.experiment = l.substr(11);
            l = r.next("experiment properties");
            if (endsWith(l, " experiment properties"))
            {
                const std::size_t n = count(r, l, " experiment properties");
                for (std::size_t i = 0; i < n; ++i)
                    log.properties.push_back(keyValue(r, r.next("experiment property")));
                l = r.next("Running on");
            }
            if (!startsWith(l, "Running on "))
                r.fail("expected 'Running on HOST'");
            log.host = l.substr(11);
            l = r.next("Starting at");
            if (!startsWith(l, "Starting at "))
                r.fail("expected 'Starting at DATE'");
            log.date = l.substr(12);
            log.setup = block(r);
            log.cpuinfo = block(r);
            l = r.next("seed");
            if (!endsWith(l, " is the random seed"))
                r.fail("expected '<seed> is the random seed'");
            log.seed = before(l, " is the random seed");
            l = r.next("seconds per run");
            if (!endsWith(l, " seconds per run"))
                r.fail("expected '<T> seconds per run'");
            log.maxTime = before(l, " seconds per run");
            l = r.next("MB per run");
            log.maxMem = before(l, " MB per run");
            l = r.next("runs per planner");
            log.runCount = before(l, " runs per planner");
            l = r.next("seconds spent");
            if (!endsWith(l, " seconds spent to collect the data"))
                r.fail("expected '<T> seconds spent to collect the data'");
            log.totalDuration = before(l, " seconds spent to collect the data");
            l = r.next("planners");
            if (endsWith(l, " enum type") || endsWith(l, " enum types"))
            {
                const std::size_t n = std::stoul(l.substr(0, l.find(' ')));
                for (std::size_t i = 0; i < n; ++i)
                    log.enums.push_back(r.next("enum"));
                l = r.next("planners");
            }
            const std::size_t np = count(r, l, " planners");
            for (std::size_t p = 0; p < np; ++p)
            {
                LogPlanner pl;
                pl.name = r.next("planner name");
                const std::size_t nc = count(r, r.next("common properties"), " common properties");
                for (std::size_t i = 0; i < nc; ++i)
                    pl.common.push_back(keyValue(r, r.next("common property")));
                const std::size_t nr = count(r, r.next("properties for each run"), " properties for each run");
                std::vector<std::string> names;
                for (std::size_t i = 0; i < nr; ++i)
                    names.push_back(r.next("run property"));
                const std::size_t runs = count(r, r.next("runs"), " runs");
                for (std::size_t i = 0; i < runs; ++i)
                {
                    const auto values = split(r.next("run values"), "; ");
                    if (values.size() != names.size())
                        r.fail("run has " + std::to_string(values.size()) + " values for " +
                               std::to_string(names.size()) + " properties");
                    std::map<std::string, std::string> run;
                    for (std::size_t k = 0; k < names.size(); ++k)
                        if (!values[k].empty())
                            run[names[k]] = values[k];
                    pl.runs.push_back(std::move(run));
                }
                l = r.next(". or progress");
                if (endsWith(l, " progress properties for each run"))
                {
                    const std::size_t nq = count(r, l, " progress properties for each run");
                    for (std::size_t i = 0; i < nq; ++i)
                        pl.progressNames.push_back(r.next("progress property"));
                    const std::size_t pr = count(r, r.next("progress runs"), " runs");
                    for (std::size_t i = 0; i < pr; ++i)
                    {
                        std::vector<std::vector<std::string>> samples;
                        for (const auto &s : split(r.next("progress run"), ";"))
                            samples.push_back(split(s, ","));
                        pl.progress.push_back(std::move(samples));
                    }
                    l = r.next(".");
                }
                if (l != ".")
                    r.fail("expected '.', got '" + l + "'");
                log.planners.push_back(std::move(pl));
            }
            return log;
        }

        OmplLog parseLogFile(const std::string &path)
        {
            std::ifstream f(path);
            if (!f)
                throw std::runtime_error("cannot read " + path);
            try
            {
                return parseLog(f);
            }
            catch (const std::exception &e)
            {
                throw std::runtime_error(path + ": " + e.what());
            }
        }

        void writeLog(std::ostream &out, const OmplLog &log)
        {
            out << log.versionLine << "\n";
            out << "Experiment " << log.experiment << "\n";
            out << log.properties.size() << " experiment properties\n";
            for (const auto &kv : log.properties)
                out << kv.first << " = " << kv.second << "\n";
            out << "Running on " << log.host << "\n";
            out << "Starting at " << log.date << "\n";
            out << "<<<|\n" << log.setup << "|>>>\n";
            out << "<<<|\n" << log.cpuinfo << "|>>>\n";
            out << log.seed << " is the random seed\n";
            out << log.maxTime << " seconds per run\n";
            out << log.maxMem << " MB per run\n";
            out << log.runCount << " runs per planner\n";
            out << log.totalDuration << " seconds spent to collect the data\n";
            out << log.enums.size() << (log.enums.size() == 1 ? " enum type\n" : " enum types\n");
            for (const auto &e : log.enums)
                out << e << "\n";
            out << log.planners.size() << " planners\n";
            for (const auto &pl : log.planners)
            {
                out << pl.name << "\n";
                out << pl.common.size() << " common properties\n";
                for (const auto &kv : pl.common)
                    out << kv.first << " = " << kv.second << "\n";
                std::set<std::string> names;  // sorted union, as Benchmark writes it
                for (const auto &run : pl.runs)
                    for (const auto &kv : run)
                        names.insert(kv.first);
                out << names.size() << " properties for each run\n";
                for (const auto &n : names)
                    out << n << "\n";
                out << pl.runs.size() << " runs\n";
                for (const auto &run : pl.runs)
                {
                    for (const auto &n : names)
                    {
                        auto it = run.find(n);
                        if (it != run.end())
                            out << it->second;
                        out << "; ";
                    }
                    out << "\n";
                }
                if (!pl.progressNames.empty())
                {
                    out << pl.progressNames.size() << " progress properties for each run\n";
                    for (const auto &n : pl.progressNames)
                        out << n << "\n";
                    out << pl.progress.size() << " runs\n";
                    for (const auto &run : pl.progress)
                    {
                        for (const auto &sample : run)
                        {
                            for (const auto &v : sample)
                                out << v << ",";
                            out << ";";
                        }
                        out << "\n";
                    }
                }
                out << ".\n";
            }
        }

        bool sqlSafeName(const std::string &name)
        {
            static const std::set<std::string> keywords = {
                "abort",       "action",   "add",        "all",    "alter",  "and",    "as",    "asc",     "between",
                "by",          "case",     "check",      "column", "commit", "create", "cross", "default", "delete",
                "desc",        "distinct", "drop",       "else",   "end",    "exists", "from",  "group",   "having",
                "in",          "index",    "inner",      "insert", "into",   "is",     "join",  "key",     "left",
                "like",        "limit",    "not",        "null",   "of",     "offset", "on",    "or",      "order",
                "outer",       "primary",  "references", "right",  "select", "set",    "table", "then",    "to",
                "transaction", "union",    "unique",     "update", "using",  "values", "when",  "where"};
            if (name.empty() || !(std::islower((unsigned char)name[0]) || name[0] == '_'))
                return false;
            for (char c : name)
                if (!(std::islower((unsigned char)c) || std::isdigit((unsigned char)c) || c == '_'))
                    return false;
            return keywords.count(name) == 0;
        }

        std::string sqlName(const std::string &name)
        {
            std::string o;
            for (char c : name)
                o += std::isalnum((unsigned char)c) ? (char)std::tolower((unsigned char)c) : '_';
            if (o.empty() || std::isdigit((unsigned char)o[0]))
                o = "_" + o;
            return o;
        }
    }  // namespace harness
}  // namespace ompl_scope
