/* ompl_scope tools: the command-line contract every executable shares. */
#pragma once

#include "ompl_scope/util/Error.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

namespace ompl_scope::harness
{
    /** \brief The value of a numeric flag; InputError naming the flag when it is not a finite number. */
    inline double cliNumber(const std::string &flag, const std::string &v)
    {
        char *end = nullptr;
        const double d = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0' || !std::isfinite(d))
            throw InputError("command line", flag, "expected a number, got '" + v + "'");
        return d;
    }

    /** \brief The value after flag argv[i] (i advances to it); InputError naming the flag when missing. */
    inline std::string cliValue(int argc, char **argv, int &i)
    {
        if (i + 1 >= argc)
            throw InputError("command line", argv[i], "missing value");
        return argv[++i];
    }

    /** \brief Runs body() and maps the project's error contract onto exit codes: 2 and the message
        (plus usage, when given) for an InputError, 1 for any other failure. */
    template <typename Body>
    int guardedMain(const char *tool, Body &&body, const char *usage = nullptr)
    {
        try
        {
            return body();
        }
        catch (const InputError &e)
        {
            std::fprintf(stderr, "%s: %s\n%s", tool, e.what(), usage ? usage : "");
            return 2;
        }
        catch (const std::exception &e)
        {
            std::fprintf(stderr, "%s: internal error: %s\n", tool, e.what());
            return 1;
        }
    }
}  // namespace ompl_scope::harness
