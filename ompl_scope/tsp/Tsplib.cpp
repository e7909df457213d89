#include "ompl_scope/tsp/Tsplib.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <vector>

#include "ompl_scope/util/Error.h"

namespace ompl_scope
{
    namespace tsp
    {
        namespace
        {
            constexpr int kMaxDimension = 20000;  // dense matrix: 3.2 GB beyond this

            std::string trim(const std::string &s)
            {
                const auto b = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
                return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
            }

            /** Whitespace-separated tokens across lines, remembering each token's line number. */
            class Tokens
            {
            public:
                Tokens(std::istream &in, const std::string &source) : in_(in), source_(source) {}

                /** Next non-empty line (trimmed); false at end of input. */
                bool line(std::string &out)
                {
                    std::string raw;
                    while (std::getline(in_, raw))
                    {
                        ++lineNo_;
                        out = trim(raw);
                        if (!out.empty())
                            return true;
                    }
                    return false;
                }

                /** Next number, which may continue on following lines. */
                double number(const std::string &expected)
                {
                    while (!(words_ >> word_))
                    {
                        std::string text;
                        if (!line(text))
                            throw InputError(source_, "line " + std::to_string(lineNo_),
                                             "unexpected end of file, expected " + expected);
                        words_.clear();
                        words_.str(text);
                    }
                    char *end = nullptr;
                    const double v = std::strtod(word_.c_str(), &end);
                    if (end == word_.c_str() || *end != '\0' || !std::isfinite(v))
                        fail("expected " + expected + ", got '" + word_ + "'");
                    return v;
                }

                /** Rest of the current line must be empty (one record per line). */
                void endRecord()
                {
                    if (words_ >> word_)
                        fail("unexpected '" + word_ + "' at end of record");
                    words_.clear();
                    words_.str("");
                }

                [[noreturn]] void fail(const std::string &what) const
                {
                    throw InputError(source_, "line " + std::to_string(lineNo_), what);
                }

            private:
                std::istream &in_;
                std::string source_;
                std::istringstream words_;
                std::string word_;
                int lineNo_{0};
            };

            double roundedDistance(double dx, double dy, bool ceiling)
            {
                const double d = std::sqrt(dx * dx + dy * dy);
                return ceiling ? std::ceil(d) : std::floor(d + 0.5);  // TSPLIB nint
            }

            /** NODE_COORD_SECTION: n coordinate records, the matrix of their rounded distances. */
            CostMatrix readCoordSection(Tokens &tokens, const std::string &source, int n, const std::string &weights)
            {
                if (weights != "EUC_2D" && weights != "CEIL_2D")
                    throw InputError(source, "EDGE_WEIGHT_TYPE",
                                     "expected EUC_2D or CEIL_2D with NODE_COORD_SECTION, got '" + weights + "'");
                std::vector<double> x(n), y(n);
                std::vector<char> seen(n, 0);
                for (int k = 0; k < n; ++k)
                {
                    const double id = tokens.number("a node id");
                    if (id != std::floor(id) || id < 1 || id > n || seen[(int)id - 1])
                        tokens.fail("expected a new node id in 1.." + std::to_string(n));
                    seen[(int)id - 1] = 1;
                    x[(int)id - 1] = tokens.number("an x coordinate");
                    y[(int)id - 1] = tokens.number("a y coordinate");
                    tokens.endRecord();
                }
                CostMatrix costs(n);
                for (int i = 0; i < n; ++i)
                    for (int j = 0; j < n; ++j)
                        costs(i, j) = i == j ? 0.0 : roundedDistance(x[i] - x[j], y[i] - y[j], weights == "CEIL_2D");
                return costs;
            }

            /** EDGE_WEIGHT_SECTION: the explicit weights of `format`. */
            CostMatrix readWeightSection(Tokens &tokens, const std::string &source, int n, const std::string &type,
                                         const std::string &weights,
                                         const std::function<const std::string &(const std::string &)> &need)
            {
                if (weights != "EXPLICIT")
                    throw InputError(source, "EDGE_WEIGHT_TYPE",
                                     "expected EXPLICIT with EDGE_WEIGHT_SECTION, got '" + weights + "'");
                const std::string &format = need("EDGE_WEIGHT_FORMAT");
                // Which (i, j) entries the format lists, in file order.
                const bool full = format == "FULL_MATRIX", upper = format.rfind("UPPER_", 0) == 0,
                           lower = format.rfind("LOWER_", 0) == 0;
                const bool diag = format == "UPPER_DIAG_ROW" || format == "LOWER_DIAG_ROW";
                if (!full && !((upper || lower) && (diag || format == "UPPER_ROW" || format == "LOWER_ROW")))
                    throw InputError(
                        source, "EDGE_WEIGHT_FORMAT",
                        "expected FULL_MATRIX, UPPER_ROW, LOWER_ROW, UPPER_DIAG_ROW or LOWER_DIAG_ROW, got '" + format +
                            "'");
                if (!full && type == "ATSP")
                    throw InputError(source, "EDGE_WEIGHT_FORMAT", "ATSP needs FULL_MATRIX, got '" + format + "'");
                auto entries = [&](auto &&visit)
                {
                    for (int i = 0; i < n; ++i)
                    {
                        const int from = full ? 0 : upper ? (diag ? i : i + 1) : 0;
                        const int to = full ? n : upper ? n : (diag ? i + 1 : i);
                        for (int j = from; j < to; ++j)
                            visit(i, j);
                    }
                };
                std::vector<double> weightsRead;  // grows with the file, not with DIMENSION
                entries([&](int, int) { weightsRead.push_back(tokens.number("an edge weight")); });
                tokens.endRecord();
                CostMatrix costs(n);
                std::size_t k = 0;
                entries(
                    [&](int i, int j)
                    {
                        costs(i, j) = weightsRead[k++];
                        if (!full)
                            costs(j, i) = costs(i, j);
                    });
                for (int i = 0; i < n; ++i)
                    costs(i, i) = 0.0;  // TSPLIB ATSP files put "infinity" there
                if (type == "TSP" && !costs.isSymmetric(0.0))
                    throw InputError(source, "EDGE_WEIGHT_SECTION", "TYPE is TSP but the matrix is not symmetric");
                return costs;
            }
        }  // namespace

        TsplibInstance parseTsplib(std::istream &in, const std::string &source)
        {
            Tokens tokens(in, source);
            std::map<std::string, std::string> header;
            auto need = [&](const std::string &key) -> const std::string &
            {
                auto it = header.find(key);
                if (it == header.end())
                    throw InputError(source, key, "missing (required before the data section)");
                return it->second;
            };
            TsplibInstance inst;
            int n = 0;
            bool haveData = false;
            std::string text;
            while (tokens.line(text))
            {
                if (text == "EOF")
                    break;
                const auto colon = text.find(':');
                std::string key = trim(text.substr(0, colon));
                if (key.size() > 8 && key.compare(key.size() - 8, 8, "_SECTION") == 0)
                {
                    if (colon != std::string::npos && !trim(text.substr(colon + 1)).empty())
                        tokens.fail("expected data on the lines after " + key);
                    const std::string &dim = need("DIMENSION");
                    char *end = nullptr;
                    const long d = std::strtol(dim.c_str(), &end, 10);
                    if (*end != '\0' || d < 1 || d > kMaxDimension)
                        throw InputError(
                            source, "DIMENSION",
                            "expected an integer in 1.." + std::to_string(kMaxDimension) + ", got '" + dim + "'");
                    n = (int)d;
                    inst.type = need("TYPE");
                    if (inst.type != "TSP" && inst.type != "ATSP")
                        throw InputError(source, "TYPE", "expected TSP or ATSP, got '" + inst.type + "'");
                    const std::string &weights = need("EDGE_WEIGHT_TYPE");
                    // The n x n matrix (3.2 GB at the largest n) is allocated only once the
                    // data is read: a short file claiming a large DIMENSION must fail first.
                    if (key == "NODE_COORD_SECTION")
                    {
                        inst.costs = readCoordSection(tokens, source, n, weights);
                        haveData = true;
                    }
                    else if (key == "EDGE_WEIGHT_SECTION")
                    {
                        inst.costs = readWeightSection(tokens, source, n, inst.type, weights, need);
                        haveData = true;
                    }
                    else if (key == "DISPLAY_DATA_SECTION")
                    {
                        for (int k = 0; k < 3 * n; ++k)
                            tokens.number("display data");
                        tokens.endRecord();
                    }
                    else
                        tokens.fail("unsupported section " + key);
                    continue;
                }
                if (colon == std::string::npos)
                    tokens.fail("expected 'KEYWORD : value' or a *_SECTION line, got '" + text + "'");
                if (haveData)
                    tokens.fail("header keyword " + key + " after the data section");
                header[key] = trim(text.substr(colon + 1));
            }
            if (!haveData)
                throw InputError(source,
                                 header.count("EDGE_WEIGHT_TYPE") && header["EDGE_WEIGHT_TYPE"] == "EXPLICIT" ?
                                     "EDGE_WEIGHT_SECTION" :
                                     "NODE_COORD_SECTION",
                                 "missing");
            inst.name = header.count("NAME") ? header["NAME"] : std::string();
            return inst;
        }

        TsplibInstance readTsplib(const std::string &path)
        {
            std::ifstream in(path);
            if (!in)
                throw InputError(path, "file", "cannot open for reading");
            return parseTsplib(in, path);
        }
    }  // namespace tsp
}  // namespace ompl_scope
