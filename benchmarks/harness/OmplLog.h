/* ompl_scope harness: the OMPL benchmark log (Benchmark::saveResultsToStream, 1.5.2) as data. */
#pragma once

#include <istream>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace ompl_scope
{
    namespace harness
    {
        /** \brief One planner's block of a log: settings, runs and progress. */
        struct LogPlanner
        {
            /** \brief Name as logged ("geometric_<name>"). */
            std::string name;
            /** \brief Common properties "key = value", in log order. */
            std::vector<std::pair<std::string, std::string>> common;
            /** \brief Per run: property "<name words> <TYPE>" -> value (missing = empty). */
            std::vector<std::map<std::string, std::string>> runs;
            /** \brief Progress property names ("<name> <TYPE>"); empty when there is none. */
            std::vector<std::string> progressNames;
            /** \brief Per run: samples, each one value per progressNames entry. */
            std::vector<std::vector<std::vector<std::string>>> progress;
        };

        /** \brief A whole log. Parsing keeps everything saveResultsToStream writes, so that
            write(parse(x)) reproduces x for a log OMPL wrote. */
        struct OmplLog
        {
            /** \brief "OMPL version ..." line as written (Debian's OMPL_VERSION is empty). */
            std::string versionLine{"OMPL version "};
            /** \brief Experiment name (one word: the importer keeps only the last token). */
            std::string experiment{"NO_NAME"};
            /** \brief Experiment properties "<name> <TYPE>" -> value, in order. */
            std::vector<std::pair<std::string, std::string>> properties;
            /** \brief Host. */
            std::string host{"UNKNOWN"};
            /** \brief Start date as written. */
            std::string date;
            /** \brief Setup text between the first <<<| |>>> pair (lines joined with '\n'). */
            std::string setup;
            /** \brief CPU info text between the second pair. */
            std::string cpuinfo;
            /** \brief Seed line's value. */
            std::string seed{"1"};
            /** \brief Time limit per run (s) as written. */
            std::string maxTime{"0"};
            /** \brief Memory limit per run (MB) as written. */
            std::string maxMem{"0"};
            /** \brief Runs per planner as written. */
            std::string runCount{"0"};
            /** \brief Seconds spent to collect the data, as written. */
            std::string totalDuration{"0"};
            /** \brief Enum lines ("status|Unknown status|..."). */
            std::vector<std::string> enums;
            /** \brief Planner blocks. */
            std::vector<LogPlanner> planners;
        };

        /** \brief Parses a log; throws std::runtime_error naming the line that does not fit. */
        OmplLog parseLog(std::istream &in);
        /** \brief Parses the log file at path. */
        OmplLog parseLogFile(const std::string &path);
        /** \brief Writes log exactly as Benchmark::saveResultsToStream lays it out. */
        void writeLog(std::ostream &out, const OmplLog &log);

        /** \brief True when name (without its TYPE) is a safe SQL column: [a-z_][a-z0-9_]*, not a
            keyword the importer's ALTER TABLE would trip on. */
        bool sqlSafeName(const std::string &name);
        /** \brief name lower-cased with every other character turned into '_'. */
        std::string sqlName(const std::string &name);
    }  // namespace harness
}  // namespace ompl_scope
