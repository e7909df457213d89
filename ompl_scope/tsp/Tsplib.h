/* ompl_scope: reader for the TSPLIB subset the TSP stage is tested and benchmarked on. */
#pragma once

#include <istream>
#include <string>

#include "ompl_scope/tsp/CostMatrix.h"

namespace ompl_scope
{
    namespace tsp
    {
        /** \brief A TSPLIB instance reduced to what the solvers need. */
        struct TsplibInstance
        {
            /** \brief NAME, or empty. */
            std::string name;
            /** \brief "TSP" or "ATSP". */
            std::string type;
            /** \brief Travel costs; the diagonal is set to 0. */
            CostMatrix costs;
        };

        /** \brief Reads a TSPLIB file. Supported: TYPE TSP or ATSP; EDGE_WEIGHT_TYPE EUC_2D or CEIL_2D
            (NODE_COORD_SECTION, distances rounded as TSPLIB does) or EXPLICIT with
            EDGE_WEIGHT_FORMAT FULL_MATRIX, UPPER_ROW, LOWER_ROW, UPPER_DIAG_ROW or LOWER_DIAG_ROW
            (EDGE_WEIGHT_SECTION); DISPLAY_DATA_SECTION is skipped; EOF is optional. Throws
            InputError(path, "line N" or keyword, expectation) on anything else. */
        TsplibInstance readTsplib(const std::string &path);

        /** \brief Same as readTsplib on an open stream; source names the input in errors. */
        TsplibInstance parseTsplib(std::istream &in, const std::string &source);
    }  // namespace tsp
}  // namespace ompl_scope
