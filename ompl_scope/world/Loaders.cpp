/* ompl_scope: STL and EPEE-yaml readers (PCD: LoadPcd.cpp, OctoMap: LoadOctomap.cpp). Every
   failure is an InputError that names the file, where in it, and what was expected. */
#include "ompl_scope/world/Loaders.h"

#include "ompl_scope/util/Error.h"
#include "ompl_scope/world/detail/TextScanner.h"

#include <yaml-cpp/yaml.h>

#include <strings.h>
#include <Eigen/Dense>
#include <array>
#include <cstring>
#include <map>

namespace ompl_scope
{
    namespace
    {
        bool iequals(const std::string &a, const char *b)
        {
            return strcasecmp(a.c_str(), b) == 0;
        }

        /** \brief Little-endian float at p, independent of the host byte order. */
        float readLeFloat(const char *p)
        {
            const auto *u = reinterpret_cast<const unsigned char *>(p);
            const std::uint32_t bits = (std::uint32_t)u[0] | ((std::uint32_t)u[1] << 8) | ((std::uint32_t)u[2] << 16) |
                                       ((std::uint32_t)u[3] << 24);
            float f;
            std::memcpy(&f, &bits, 4);
            return f;
        }

        std::uint32_t readLeU32(const char *p)
        {
            float f = readLeFloat(p);
            std::uint32_t u;
            std::memcpy(&u, &f, 4);
            return u;
        }

        /** \brief Merges bit-identical vertices (STL stores each triangle's corners separately). */
        class VertexPool
        {
        public:
            explicit VertexPool(TriangleMesh &m) : mesh_(m) {}
            int add(const Eigen::Vector3d &v)
            {
                auto it = index_.emplace(std::array<double, 3>{v.x(), v.y(), v.z()}, (int)mesh_.vertices.size());
                if (it.second)
                    mesh_.vertices.push_back(v);
                return it.first->second;
            }

        private:
            TriangleMesh &mesh_;
            std::map<std::array<double, 3>, int> index_;
        };

        /** \brief True for text: an ASCII STL has no control bytes besides whitespace. */
        bool looksLikeText(const std::string &d)
        {
            for (unsigned char c : d)
                if ((c < 32 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v') || c == 127)
                    return false;
            return true;
        }

        TriangleMesh parseBinaryStl(const std::string &path, const std::string &d, std::uint32_t n)
        {
            TriangleMesh mesh;
            VertexPool pool(mesh);
            mesh.triangles.reserve(n);
            for (std::uint32_t i = 0; i < n; ++i)
            {
                const char *rec = d.data() + 84 + 50 * (std::size_t)i;
                Eigen::Vector3i tri;
                for (int j = 0; j < 3; ++j)
                {
                    // Each record: normal (3 floats, ignored), 3 vertices, 2 attribute bytes.
                    Eigen::Vector3d v(readLeFloat(rec + 12 + 12 * j), readLeFloat(rec + 16 + 12 * j),
                                      readLeFloat(rec + 20 + 12 * j));
                    if (!v.allFinite())
                        throw InputError(path, "triangle " + std::to_string(i),
                                         "vertex " + std::to_string(j) + " is NaN or infinite");
                    tri[j] = pool.add(v);
                }
                mesh.triangles.push_back(tri);
            }
            return mesh;
        }

        TriangleMesh parseAsciiStl(const std::string &path, const std::string &d)
        {
            TriangleMesh mesh;
            VertexPool pool(mesh);
            detail::TextScanner sc(d);
            std::string tok;
            auto expect = [&](const char *word)
            {
                if (!sc.next(tok))
                    throw InputError(path, sc.where(), std::string("expected '") + word + "', found end of file");
                if (!iequals(tok, word))
                    throw InputError(path, sc.where(), std::string("expected '") + word + "', found '" + tok + "'");
            };
            // Normals are ignored (exporters write NaN there); vertex coordinates must be finite.
            auto number = [&](bool vertex)
            {
                if (!sc.next(tok))
                    throw InputError(path, sc.where(), "expected a number, found end of file");
                char *e = nullptr;
                const double x = std::strtod(tok.c_str(), &e);
                if (e != tok.c_str() + tok.size())
                    throw InputError(path, sc.where(), "expected a number, found '" + tok + "'");
                if (vertex && !std::isfinite(x))
                    throw InputError(path, sc.where(), "vertex coordinate is NaN or infinite");
                return x;
            };
            expect("solid");
            sc.skipLine();  // the solid's name
            while (true)
            {
                if (!sc.next(tok))
                    throw InputError(path, sc.where(), "expected 'facet' or 'endsolid', found end of file");
                if (iequals(tok, "endsolid"))
                {
                    sc.skipLine();
                    if (!sc.next(tok))
                        break;
                    if (!iequals(tok, "solid"))  // several solids may follow each other
                        throw InputError(path, sc.where(), "expected 'solid' or end of file, found '" + tok + "'");
                    sc.skipLine();
                    continue;
                }
                if (!iequals(tok, "facet"))
                    throw InputError(path, sc.where(), "expected 'facet' or 'endsolid', found '" + tok + "'");
                expect("normal");
                for (int k = 0; k < 3; ++k)
                    number(false);
                expect("outer");
                expect("loop");
                Eigen::Vector3i tri;
                for (int j = 0; j < 3; ++j)
                {
                    expect("vertex");
                    Eigen::Vector3d v;
                    for (int k = 0; k < 3; ++k)
                        v[k] = number(true);
                    tri[j] = pool.add(v);
                }
                expect("endloop");
                expect("endfacet");
                mesh.triangles.push_back(tri);
            }
            return mesh;
        }
    }  // namespace

    TriangleMesh loadStl(const std::string &path)
    {
        const std::string d = detail::readWholeFile(path);
        TriangleMesh mesh;
        // Size first: binary STLs from many exporters (all the shared ones) begin with "solid".
        const std::uint64_t n = d.size() >= 84 ? readLeU32(d.data() + 80) : 0;
        if (d.size() >= 84 && 84 + 50 * n == d.size())
            mesh = parseBinaryStl(path, d, (std::uint32_t)n);
        else if (looksLikeText(d))
        {
            std::string first;
            detail::TextScanner sc(d);
            if (!sc.next(first) || !iequals(first, "solid"))
                throw InputError(path, "header",
                                 "not an STL: expected 'solid' (ASCII) or a binary STL of 84 + 50 * count bytes");
            mesh = parseAsciiStl(path, d);
        }
        else if (d.size() < 84)
            throw InputError(path, "header",
                             "file has " + std::to_string(d.size()) + " bytes, shorter than a binary STL header (84)");
        else
        {
            const std::size_t whole = (d.size() - 84) / 50;
            throw InputError(path, "triangle " + std::to_string(std::min<std::uint64_t>(whole, n)),
                             "binary STL declares " + std::to_string(n) + " triangles (" + std::to_string(84 + 50 * n) +
                                 " bytes) but the file has " + std::to_string(d.size()) +
                                 " bytes (truncated or corrupt)");
        }
        if (mesh.triangles.empty())
            throw InputError(path, "triangle count", "the file holds no triangles; expected at least one");
        return mesh;
    }

    SceneTransform loadEpeeTransform(const std::string &path)
    {
        detail::readWholeFile(path);
        YAML::Node root;
        try
        {
            root = YAML::LoadFile(path);
        }
        catch (const YAML::Exception &e)
        {
            throw InputError(path, "line " + std::to_string(e.mark.line + 1), std::string("invalid YAML: ") + e.msg);
        }
        const YAML::Node cfg = root["map_config"];
        if (!cfg || !cfg.IsMap())
            throw InputError(path, "map_config", "missing; expected an EPEE scene yaml with a map_config map");
        SceneTransform tf;
        if (const YAML::Node T = cfg["T_m_w"])
        {
            const char *key = "map_config.T_m_w";
            const std::string expected = "expected a 4x4 list of lists of numbers";
            if (!T.IsSequence() || T.size() != 4)
                throw InputError(path, key, expected);
            for (int r = 0; r < 4; ++r)
            {
                if (!T[r].IsSequence() || T[r].size() != 4)
                    throw InputError(path, key, expected + " (row " + std::to_string(r) + ")");
                for (int c = 0; c < 4; ++c)
                {
                    try
                    {
                        tf.T_m_w(r, c) = T[r][c].as<double>();
                    }
                    catch (const YAML::Exception &)
                    {
                        throw InputError(path, key, expected + " (row " + std::to_string(r) + ")");
                    }
                    if (!std::isfinite(tf.T_m_w(r, c)))
                        throw InputError(path, key, expected + " (non-finite entry)");
                }
            }
            if (!tf.T_m_w.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9))
                throw InputError(path, key, "last row must be [0, 0, 0, 1]");
            // toWorld inverts with R^T, which is right only for an orthonormal R.
            const Eigen::Matrix3d R = tf.T_m_w.topLeftCorner<3, 3>();
            if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6))
                throw InputError(path, key, "the top-left 3x3 block must be a rotation (R^T R = I)");
        }
        if (const YAML::Node s = cfg["scale"])
        {
            try
            {
                tf.scale = s.as<double>();
            }
            catch (const YAML::Exception &)
            {
                throw InputError(path, "map_config.scale", "expected a positive number");
            }
            if (!std::isfinite(tf.scale) || tf.scale <= 0.0)
                throw InputError(path, "map_config.scale", "expected a positive number");
        }
        return tf;
    }
}  // namespace ompl_scope
