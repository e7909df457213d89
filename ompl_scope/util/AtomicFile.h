/* ompl_scope: outputs are written to a temporary name and renamed when complete. */
#pragma once

#include <fstream>
#include <functional>
#include <string>

namespace ompl_scope
{
    /** \brief Writes path atomically: fill(stream) writes into "<path>.tmp.<pid>", which is renamed
        to path only if fill returns without throwing and the stream is good. Throws
        std::runtime_error on I/O failure; never leaves a partial file at path. */
    void writeFileAtomically(const std::string &path, const std::function<void(std::ostream &)> &fill);

    /** \brief Temporary sibling name for path (same directory, so rename is atomic). */
    std::string temporaryNameFor(const std::string &path);
}  // namespace ompl_scope
