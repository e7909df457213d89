/* ompl_scope: PCD v0.7 reader (DATA ascii / binary), float fields x y z, others skipped. */
#include "ompl_scope/world/Loaders.h"

#include "ompl_scope/util/Error.h"
#include "ompl_scope/world/detail/TextScanner.h"

#include <cstring>
#include <sstream>

namespace ompl_scope
{
    namespace
    {
        /** \brief The parsed header: one entry per field in SIZE/TYPE/COUNT. */
        struct PcdHeader
        {
            std::vector<std::string> fields;
            std::vector<int> size, count;
            std::vector<char> type;
            long long width{-1}, height{1}, points{-1};
            std::string data;
            std::size_t dataBegin{0};  // byte offset of the first data byte
            int dataLine{0};           // 1-based line of the first data line
        };

        std::vector<std::string> splitWords(const std::string &line)
        {
            std::istringstream in(line);
            std::vector<std::string> w;
            for (std::string t; in >> t;)
                w.push_back(t);
            return w;
        }

        long long toCount(const std::string &path, const std::string &key, const std::string &tok)
        {
            char *e = nullptr;
            const long long v = std::strtoll(tok.c_str(), &e, 10);
            // The cap keeps WIDTH * HEIGHT and the record arithmetic far from overflow.
            if (tok.empty() || e != tok.c_str() + tok.size() || v < 0 || v > 1000000000LL)
                throw InputError(path, key, "expected an integer in [0, 1e9], found '" + tok + "'");
            return v;
        }

        PcdHeader readHeader(const std::string &path, const std::string &d)
        {
            PcdHeader h;
            std::size_t pos = 0;
            int line = 0;
            while (pos < d.size())
            {
                const std::size_t eol = std::min(d.find('\n', pos), d.size());
                const std::vector<std::string> w = splitWords(d.substr(pos, eol - pos));
                pos = eol + 1;
                ++line;
                if (w.empty() || w[0][0] == '#')
                    continue;
                const std::string &k = w[0];
                const std::vector<std::string> v(w.begin() + 1, w.end());
                if (k == "VERSION")
                {
                    if (v.size() != 1 || (v[0] != "0.7" && v[0] != ".7"))
                        throw InputError(path, "VERSION", "expected 0.7");
                }
                else if (k == "FIELDS")
                    h.fields = v;
                else if (k == "SIZE" || k == "COUNT")
                {
                    std::vector<int> &dst = k == "SIZE" ? h.size : h.count;
                    dst.clear();
                    for (const std::string &t : v)
                    {
                        dst.push_back((int)toCount(path, k, t));
                        if (k == "SIZE" && dst.back() != 1 && dst.back() != 2 && dst.back() != 4 && dst.back() != 8)
                            throw InputError(path, "SIZE", "expected 1, 2, 4 or 8 bytes, found '" + t + "'");
                    }
                }
                else if (k == "TYPE")
                {
                    h.type.clear();
                    for (const std::string &t : v)
                    {
                        if (t.size() != 1 || std::strchr("IUF", t[0]) == nullptr)
                            throw InputError(path, "TYPE", "expected I, U or F, found '" + t + "'");
                        h.type.push_back(t[0]);
                    }
                }
                else if (k == "WIDTH" || k == "HEIGHT" || k == "POINTS")
                {
                    if (v.size() != 1)
                        throw InputError(path, k, "expected one integer");
                    (k == "WIDTH" ? h.width : k == "HEIGHT" ? h.height : h.points) = toCount(path, k, v[0]);
                }
                else if (k == "VIEWPOINT")
                {
                    // The acquisition pose; the points are already in the cloud's frame.
                    if (v.size() != 7)
                        throw InputError(path, "VIEWPOINT", "expected 7 numbers (tx ty tz qw qx qy qz)");
                }
                else if (k == "DATA")
                {
                    if (v.size() != 1)
                        throw InputError(path, "DATA", "expected ascii or binary");
                    h.data = v[0];
                    h.dataBegin = std::min(pos, d.size());
                    h.dataLine = line + 1;
                    break;
                }
                else
                    throw InputError(path, "line " + std::to_string(line), "unknown PCD header keyword '" + k + "'");
            }
            if (h.data.empty())
                throw InputError(path, "DATA", "missing; not a PCD file (header must end with a DATA line)");
            if (h.fields.empty())
                throw InputError(path, "FIELDS", "missing");
            if (h.count.empty())
                h.count.assign(h.fields.size(), 1);  // COUNT is optional, 1 per field
            const std::string n = std::to_string(h.fields.size());
            if (h.size.size() != h.fields.size())
                throw InputError(path, "SIZE", "expected " + n + " values, one per field");
            if (h.type.size() != h.fields.size())
                throw InputError(path, "TYPE", "expected " + n + " values, one per field");
            if (h.count.size() != h.fields.size())
                throw InputError(path, "COUNT", "expected " + n + " values, one per field");
            if (h.width < 0)
                throw InputError(path, "WIDTH", "missing");
            if (h.points < 0)
                h.points = h.width * h.height;
            if (h.points != h.width * h.height)
                throw InputError(path, "POINTS",
                                 "expected WIDTH * HEIGHT = " + std::to_string(h.width * h.height) + ", found " +
                                     std::to_string(h.points));
            if (h.points == 0)
                throw InputError(path, "POINTS", "the cloud holds no points; expected at least one");
            return h;
        }
    }  // namespace

    std::vector<Eigen::Vector3d> loadPcd(const std::string &path)
    {
        const std::string d = detail::readWholeFile(path);
        const PcdHeader h = readHeader(path, d);

        // Value slot (ascii) and byte offset (binary) of x, y, z within a record.
        long long slot[3] = {-1, -1, -1};
        std::size_t offset[3] = {0, 0, 0};
        long long values = 0;  // COUNT <= 1e9 per field: beyond int
        std::size_t record = 0;
        for (std::size_t f = 0; f < h.fields.size(); ++f)
        {
            for (int a = 0; a < 3; ++a)
                if (h.fields[f] == std::string(1, "xyz"[a]))
                {
                    if (h.type[f] != 'F' || h.size[f] != 4 || h.count[f] != 1)
                        throw InputError(path, "FIELDS", "field " + h.fields[f] + " must be TYPE F, SIZE 4, COUNT 1");
                    slot[a] = values;
                    offset[a] = record;
                }
            values += h.count[f];
            record += (std::size_t)h.size[f] * h.count[f];
        }
        for (int a = 0; a < 3; ++a)
            if (slot[a] < 0)
                throw InputError(path, "FIELDS",
                                 std::string("no '") + "xyz"[a] + "' field; expected float fields x y z");

        std::vector<Eigen::Vector3d> pts;
        pts.reserve((std::size_t)std::min<long long>(h.points, (long long)d.size()));  // POINTS may lie
        auto badValue = [&](const std::string &where, int a)
        { return InputError(path, where, std::string(1, "xyz"[a]) + " is not a finite number"); };
        if (h.data == "ascii")
        {
            // One point per non-empty line; only x, y, z are parsed, the rest is skipped.
            detail::TextScanner sc(d, h.dataBegin);
            std::string tok;
            bool more = sc.next(tok);
            for (long long i = 0; i < h.points; ++i)
            {
                if (!more)
                    throw InputError(
                        path, "POINTS",
                        "expected " + std::to_string(h.points) + " points, data ends after " + std::to_string(i));
                const int line = sc.line();
                Eigen::Vector3d p = Eigen::Vector3d::Zero();
                for (long long v = 0; v < values; ++v)
                {
                    if (!more || sc.line() != line)
                        throw InputError(path, "line " + std::to_string(line + h.dataLine - 1),
                                         "expected " + std::to_string(values) + " values, found " + std::to_string(v));
                    for (int a = 0; a < 3; ++a)
                        if (slot[a] == v && !detail::parseFinite(tok, p[a]))
                            throw badValue("line " + std::to_string(line + h.dataLine - 1), a);
                    more = sc.next(tok);
                }
                if (more && sc.line() == line)
                    throw InputError(path, "line " + std::to_string(line + h.dataLine - 1),
                                     "expected " + std::to_string(values) + " values, found more");
                // Round through float, as stored, so ascii and binary copies of a cloud agree.
                pts.push_back(p.cast<float>().cast<double>());
            }
            if (more)
                throw InputError(path, "line " + std::to_string(sc.line() + h.dataLine - 1),
                                 "data continues after POINTS = " + std::to_string(h.points) + " points");
        }
        else if (h.data == "binary")
        {
            // Divide rather than multiply: a lying POINTS must not overflow the size check.
            if ((std::size_t)h.points > (d.size() - h.dataBegin) / record)
                throw InputError(path, "DATA",
                                 "binary data holds " + std::to_string(d.size() - h.dataBegin) +
                                     " bytes; expected POINTS * record size = " + std::to_string(h.points) + " * " +
                                     std::to_string(record));
            for (long long i = 0; i < h.points; ++i)
            {
                const char *rec = d.data() + h.dataBegin + (std::size_t)i * record;
                Eigen::Vector3d p;
                for (int a = 0; a < 3; ++a)
                {
                    // Records are packed little-endian; assemble bytes so the host order is moot.
                    const auto *u = reinterpret_cast<const unsigned char *>(rec + offset[a]);
                    const std::uint32_t bits = (std::uint32_t)u[0] | ((std::uint32_t)u[1] << 8) |
                                               ((std::uint32_t)u[2] << 16) | ((std::uint32_t)u[3] << 24);
                    float f;
                    std::memcpy(&f, &bits, 4);
                    if (!std::isfinite(f))
                        throw badValue("point " + std::to_string(i), a);
                    p[a] = f;
                }
                pts.push_back(p);
            }
        }
        else if (h.data == "binary_compressed")
            throw InputError(path, "DATA",
                             "binary_compressed is not supported; convert the file to ascii or binary "
                             "(e.g. pcl_convert_pcd_ascii_binary in.pcd out.pcd 1)");
        else
            throw InputError(path, "DATA", "expected ascii or binary, found '" + h.data + "'");
        return pts;
    }
}  // namespace ompl_scope
