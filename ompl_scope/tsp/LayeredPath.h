/* ompl_scope: shortest path through a layered DAG (the viewpoint refinement of FUEL, FAEP, RACER
   and FALCON: one viewpoint per tour cluster). */
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

namespace ompl_scope
{
    namespace tsp
    {
        /** \brief Edges of a layered DAG: start -> one node of layer 0 -> ... -> one node of the last
            layer. first(j) is the cost from the start to node j of layer 0, edge(l, i, j) from node i
            of layer l - 1 to node j of layer l; end(j), when given, is added after node j of the
            last layer; bound(l, i, j), when given, is a lower bound of edge(l, i, j) that spares the
            edge when even the bound cannot improve node j. */
        struct LayeredGraph
        {
            /** \brief Number of nodes per layer (every layer at least one). */
            std::vector<std::size_t> sizes;
            /** \brief Cost from the start to node j of layer 0. */
            std::function<double(std::size_t j)> first;
            /** \brief Cost from node i of layer l - 1 to node j of layer l. */
            std::function<double(std::size_t l, std::size_t i, std::size_t j)> edge;
            /** \brief Optional lower bound of edge(). */
            std::function<double(std::size_t l, std::size_t i, std::size_t j)> bound;
            /** \brief Optional cost after node j of the last layer. */
            std::function<double(std::size_t j)> end;
        };

        /** \brief The cheapest start-to-end path (Dijkstra on a DAG is a layer-by-layer relaxation):
            the chosen node of each layer, ties to the lower index. */
        std::vector<std::size_t> layeredShortestPath(const LayeredGraph &g);
    }  // namespace tsp
}  // namespace ompl_scope
