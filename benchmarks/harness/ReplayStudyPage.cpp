#include "harness/ReplayEncoding.h"
#include "harness/ReplayWriter.h"
#include "ompl_scope/util/AtomicFile.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace ompl_scope
{
    namespace harness
    {
        namespace
        {
            std::vector<std::string> cellsOf(std::string line)
            {
                // "| a | b |" -> {"a", "b"}
                std::vector<std::string> cells;
                auto trim = [](std::string s)
                {
                    const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
                    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
                };
                line = trim(line);
                if (!line.empty() && line.front() == '|')
                    line.erase(0, 1);
                if (!line.empty() && line.back() == '|')
                    line.pop_back();
                std::stringstream ss(line);
                std::string c;
                while (std::getline(ss, c, '|'))
                    cells.push_back(trim(c));
                return cells;
            }

            /** Markdown pipe tables as HTML tables; other lines as paragraphs (all escaped). */
            std::string markdownTables(const std::string &md)
            {
                std::ostringstream o;
                std::stringstream in(md);
                std::string line;
                bool inTable = false, header = false;
                while (std::getline(in, line))
                {
                    const bool row = line.find('|') != std::string::npos &&
                                     line.find_first_not_of(" \t") != std::string::npos &&
                                     line[line.find_first_not_of(" \t")] == '|';
                    if (!row && inTable)
                    {
                        o << "</table>\n";
                        inTable = false;
                    }
                    if (!row)
                    {
                        if (line.find_first_not_of(" \t#") != std::string::npos)
                            o << "<p>" << htmlEscape(line) << "</p>\n";
                        continue;
                    }
                    const auto cells = cellsOf(line);
                    if (std::all_of(cells.begin(), cells.end(),
                                    [](const std::string &c)
                                    { return !c.empty() && c.find_first_not_of("-: ") == std::string::npos; }))
                        continue;  // the separator row
                    if (!inTable)
                    {
                        o << "<table>\n";
                        inTable = true;
                        header = true;
                    }
                    o << "<tr>";
                    for (const auto &c : cells)
                        o << (header ? "<th>" : "<td>") << htmlEscape(c) << (header ? "</th>" : "</td>");
                    o << "</tr>\n";
                    header = false;
                }
                if (inTable)
                    o << "</table>\n";
                return o.str();
            }
        }  // namespace

        std::string studyPageHtml(const std::string &title, const std::string &tableMarkdown,
                                  const std::vector<std::string> &figures, const std::vector<StudyRun> &runs)
        {
            std::ostringstream o;
            o << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
              << "<title>" << htmlEscape(title) << "</title>\n<style>body{font:14px sans-serif;margin:1.5em;"
              << "color:#222}table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:"
              << "2px 8px;text-align:right}th{background:#eee}td:first-child,th:first-child{text-align:left}"
              << "img{max-width:48%;margin:4px;border:1px solid #ddd;vertical-align:top}</style></head><body>\n"
              << "<h1>" << htmlEscape(title) << "</h1>\n<h2>Table</h2>\n"
              << markdownTables(tableMarkdown) << "<h2>Figures</h2>\n";
            if (figures.empty())
                o << "<p>No figures (the study ran with --no-figures).</p>\n";
            for (const auto &f : figures)
                o << "<a href=\"" << htmlEscape(f) << "\"><img src=\"" << htmlEscape(f) << "\" alt=\"" << htmlEscape(f)
                  << "\"></a>\n";
            o << "<h2>Runs</h2>\n<table>\n<tr><th>problem</th><th>planner</th><th>run</th><th>replay</th></tr>\n";
            for (const auto &r : runs)
            {
                o << "<tr><td>" << htmlEscape(r.problem) << "</td><td>" << htmlEscape(r.label) << "</td><td>" << r.run
                  << "</td><td>";
                if (r.hasReplay)
                    o << "<a href=\"" << htmlEscape(r.relDir + "/replay.html") << "\">replay</a>";
                else
                    o << "none";
                o << "</td></tr>\n";
            }
            o << "</table>\n</body></html>\n";
            return o.str();
        }

        void writeStudyPage(const std::string &out, const std::vector<StudyRun> &runs)
        {
            std::string table;
            {
                std::ifstream in(fs::path(out) / "table.md");
                std::stringstream ss;
                ss << in.rdbuf();
                table = ss.str();
            }
            std::vector<std::string> figures;
            if (fs::is_directory(fs::path(out) / "figures"))
                for (const auto &e : fs::directory_iterator(fs::path(out) / "figures"))
                    if (e.path().extension() == ".png" || e.path().extension() == ".svg")
                        figures.push_back("figures/" + e.path().filename().string());
            std::sort(figures.begin(), figures.end());
            const std::string page =
                studyPageHtml("ompl_scope study: " + fs::path(out).filename().string(), table, figures, runs);
            writeFileAtomically((fs::path(out) / "index.html").string(), [&](std::ostream &os) { os << page; });
        }
    }  // namespace harness
}  // namespace ompl_scope
