#include "ompl_scope/util/AtomicFile.h"

#include <unistd.h>
#include <cstdio>
#include <stdexcept>

namespace ompl_scope
{
    std::string temporaryNameFor(const std::string &path)
    {
        return path + ".tmp." + std::to_string(::getpid());
    }

    void writeFileAtomically(const std::string &path, const std::function<void(std::ostream &)> &fill)
    {
        const std::string tmp = temporaryNameFor(path);
        try
        {
            std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
            if (!out)
                throw std::runtime_error(path + ": cannot open for writing");
            fill(out);
            out.flush();
            if (!out)
                throw std::runtime_error(path + ": write failed");
        }
        catch (...)
        {
            std::remove(tmp.c_str());
            throw;
        }
        if (std::rename(tmp.c_str(), path.c_str()) != 0)
        {
            std::remove(tmp.c_str());
            throw std::runtime_error(path + ": cannot rename temporary file into place");
        }
    }
}  // namespace ompl_scope
