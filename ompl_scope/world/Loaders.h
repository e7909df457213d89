/* ompl_scope: scene file readers. Each throws InputError naming the file and what is wrong. */
#pragma once

#include "ompl_scope/world/Scene.h"

#include <memory>
#include <string>
#include <vector>

namespace octomap
{
    class OcTree;
}

namespace ompl_scope
{
    /** \brief Reads a binary or ASCII STL. A file whose size is exactly 84 + 50 * count is binary,
        even when its header begins with "solid". Rejects truncated files and NaN vertices. */
    TriangleMesh loadStl(const std::string &path);

    /** \brief Reads a PCD v0.7 (DATA ascii or binary) with float fields x y z (others ignored).
        Rejects short data, NaN/inf values and missing fields. */
    std::vector<Eigen::Vector3d> loadPcd(const std::string &path);

    /** \brief Reads an OctoMap .bt (binary) or .ot (full) file of an OcTree. The header (first
        line, id, res, size) and the node stream are validated before OctoMap parses it: a
        truncated stream, a node below the tree depth, non-finite log-odds or a node count that
        differs from the header's size throw InputError naming the file and field (OctoMap's own
        reader would read past the end or allocate without bound). */
    std::shared_ptr<octomap::OcTree> loadOctomap(const std::string &path);

    /** \brief Reads T_m_w and scale from an EPEE scene yaml (map_config: ...). T_m_w defaults to
        identity when absent (darpa_tunnel.yaml has none). */
    SceneTransform loadEpeeTransform(const std::string &path);
}  // namespace ompl_scope
