/* ompl_scope: OctoMap .bt / .ot reader. OctoMap's own readers trust the file: on a truncated or
   corrupt node stream they recurse on uninitialised bytes past the tree depth, without bound.
   So the header and the whole node stream are checked here first, with the grammar OctoMap
   reads, and only a well-formed file is handed over. */
#include "ompl_scope/world/Loaders.h"

#include "ompl_scope/util/Error.h"
#include "ompl_scope/world/detail/TextScanner.h"

#include <octomap/OcTree.h>

#include <strings.h>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <sstream>

namespace ompl_scope
{
    namespace
    {
        constexpr int kTreeDepth = 16;  // OcTree's fixed depth: the finest leaves are at depth 16

        struct OctomapHeader
        {
            std::string id;
            unsigned long long size{0};  // node count the file declares
            double res{0.0};
            std::size_t dataBegin{0};
        };

        /** The header as AbstractOcTree::readHeader reads it: after the first line, keywords
            "id", "size", "res" and "#" comments until the "data" line. */
        OctomapHeader readHeader(const std::string &path, const std::string &d, const std::string &firstLine)
        {
            if (d.compare(0, firstLine.size(), firstLine) != 0)
                throw InputError(path, "line 1",
                                 "expected '" + firstLine + "' (older OctoMap formats: convert with convert_octree)");
            std::istringstream in(d);
            std::string token;
            std::getline(in, token);
            OctomapHeader h;
            bool data = false, res = false, size = false;
            while (!data && in >> token)
            {
                if (token == "id")
                    in >> h.id;
                else if (token == "res")
                    res = bool(in >> h.res);
                else if (token == "size")
                    size = bool(in >> h.size);
                data = token == "data";
                if (token == "id" || token == "res" || token == "size")
                    continue;
                in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');  // comment, unknown word, "data"
            }
            if (!data)
                throw InputError(path, "header", "no 'data' line: truncated or not an OctoMap file");
            if (!res || !std::isfinite(h.res) || h.res < 1e-6 || h.res > 1e3)
                throw InputError(path, "res", "expected a resolution in [1e-6, 1000] m");
            if (!size)
                throw InputError(path, "size", "missing; expected the node count");
            h.dataBegin = in.eof() ? d.size() : (std::size_t)in.tellg();
            return h;
        }

        [[noreturn]] void truncated(const std::string &path, unsigned long long nodes)
        {
            throw InputError(path, "data",
                             "node stream ends after " + std::to_string(nodes) + " nodes (truncated or corrupt)");
        }

        /** .bt node: two bytes, 2 bits per child (01 occupied leaf, 10 free leaf, 11 inner node,
            whose own node follows, depth first). Counts the nodes below into nodes. */
        void walkBinary(const std::string &path, const std::string &d, std::size_t &pos, int depth,
                        unsigned long long &nodes)
        {
            if (d.size() - pos < 2)
                truncated(path, nodes);
            const unsigned char bits[2] = {(unsigned char)d[pos], (unsigned char)d[pos + 1]};
            pos += 2;
            for (int i = 0; i < 8; ++i)
            {
                const int code = (bits[i / 4] >> (2 * (i % 4))) & 3;
                nodes += code != 0;
                if (code != 3)
                    continue;
                if (depth + 1 >= kTreeDepth)
                    throw InputError(path, "data", "inner node below the tree depth of " + std::to_string(kTreeDepth));
                walkBinary(path, d, pos, depth + 1, nodes);
            }
        }

        /** .ot node: a float log-odds value, one byte of child bits, then each child, depth first. */
        void walkFull(const std::string &path, const std::string &d, std::size_t &pos, int depth,
                      unsigned long long &nodes)
        {
            if (d.size() - pos < 5)
                truncated(path, nodes);
            float value;
            std::memcpy(&value, d.data() + pos, 4);
            if (!std::isfinite(value))
                throw InputError(path, "data", "node " + std::to_string(nodes) + " has a non-finite log-odds value");
            const unsigned char children = (unsigned char)d[pos + 4];
            pos += 5;
            for (int i = 0; i < 8; ++i)
            {
                if (!(children & (1u << i)))
                    continue;
                if (depth + 1 > kTreeDepth)
                    throw InputError(path, "data", "node below the tree depth of " + std::to_string(kTreeDepth));
                ++nodes;
                walkFull(path, d, pos, depth + 1, nodes);
            }
        }

        /** Walks the node stream after h; the count must be the one the header declares. */
        void checkNodes(const std::string &path, const std::string &d, const OctomapHeader &h, bool binary)
        {
            unsigned long long nodes = 0;
            if (h.size > 0)
            {
                std::size_t pos = h.dataBegin;
                nodes = 1;  // the root
                (binary ? walkBinary : walkFull)(path, d, pos, 0, nodes);
            }
            if (nodes != h.size)
                throw InputError(
                    path, "size",
                    "header declares " + std::to_string(h.size) + " nodes, the data holds " + std::to_string(nodes));
        }
    }  // namespace

    std::shared_ptr<octomap::OcTree> loadOctomap(const std::string &path)
    {
        const std::string d = detail::readWholeFile(path);
        const std::string ext = path.size() >= 3 ? path.substr(path.size() - 3) : "";
        const bool binary = strcasecmp(ext.c_str(), ".bt") == 0;
        if (!binary && strcasecmp(ext.c_str(), ".ot") != 0)
            throw InputError(path, "", "unknown OctoMap extension; expected .bt or .ot");
        const OctomapHeader h = readHeader(path, d, binary ? "# Octomap OcTree binary file" : "# Octomap OcTree file");
        if (!binary && h.id != "OcTree")
            throw InputError(path, "id", "holds an octree of type '" + h.id + "'; expected OcTree");
        checkNodes(path, d, h, binary);
        std::istringstream in(d);
        if (binary)
        {
            auto tree = std::make_shared<octomap::OcTree>(h.res);
            if (!tree->readBinary(in))
                throw InputError(path, "", "not a readable OctoMap binary (.bt) file");
            return tree;
        }
        std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(in));
        auto *tree = dynamic_cast<octomap::OcTree *>(any.get());
        if (!tree)
            throw InputError(path, "", "not a readable OctoMap (.ot) file");
        any.release();
        return std::shared_ptr<octomap::OcTree>(tree);
    }
}  // namespace ompl_scope
