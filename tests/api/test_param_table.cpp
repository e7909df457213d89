/* The parameter table of ompl_scope/README.md (between <!-- params:begin --> and
   <!-- params:end -->) is generated from every registered planner's declared parameters
   (params(): name, current value = default, getRangeSuggestion()) plus the one-line meanings of
   ompl_scope/planners/ParameterDocs.cpp; this test fails when the two differ. Regenerate the block with
     OMPL_SCOPE_UPDATE_DOCS=1 build/bin/test_param_table
   (a new parameter also needs a meaning there). */
#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/planners/ExplorationPlanner.h"
#include "ompl_scope/planners/ParameterDocs.h"
#include "ompl_scope/planners/Registry.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

using namespace ompl_scope;

namespace
{
    const char *kBegin = "<!-- params:begin -->";
    const char *kEnd = "<!-- params:end -->";

}  // namespace

TEST(ParamTable, EveryParameterHasAMeaning)
{
    std::vector<std::string> missing;
    parameterTable(PlannerRegistry::builtin(), &missing);
    std::string list;
    for (const auto &m : missing)
        list += " " + m;
    EXPECT_TRUE(missing.empty()) << "add a meaning to kMeanings in ompl_scope/planners/ParameterDocs.cpp for:" << list;
}

namespace
{
    /** Compares the block between begin and end of path with table; rewrites it when
        OMPL_SCOPE_UPDATE_DOCS is set. */
    void expectBlock(const std::string &path, const std::string &begin, const std::string &end,
                     const std::string &table)
    {
        std::ifstream in(path);
        ASSERT_TRUE(in.good()) << path;
        std::stringstream ss;
        ss << in.rdbuf();
        std::string doc = ss.str();
        const auto b = doc.find(begin), e = doc.find(end);
        ASSERT_NE(b, std::string::npos) << path << " has no " << begin;
        ASSERT_NE(e, std::string::npos) << path << " has no " << end;
        ASSERT_LT(b, e);
        const std::size_t from = b + begin.size();
        const std::string current = doc.substr(from, e - from);
        if (current != table && std::getenv("OMPL_SCOPE_UPDATE_DOCS") != nullptr)
        {
            doc.replace(from, e - from, table);
            std::ofstream(path) << doc;
            SUCCEED() << "rewrote " << path;
            return;
        }
        EXPECT_EQ(current, table) << path << " is out of date: run OMPL_SCOPE_UPDATE_DOCS=1 " << OMPL_SCOPE_BINARY_DIR
                                  << "/bin/test_param_table";
    }
}  // namespace

TEST(ParamTable, ReadmeMatchesDeclaredParameters)
{
    expectBlock(std::string(OMPL_SCOPE_SOURCE_DIR) + "/ompl_scope/README.md", kBegin, kEnd,
                parameterTable(PlannerRegistry::builtin()));
}

TEST(ParamTable, TopReadmeStatesScopesUnstatedParameters)
{
    const std::string table = scopeParameterTable(PlannerRegistry::builtin());
    for (const PaperParameter &p : scopePaperParameters())
        EXPECT_EQ(table.find("| `" + p.name + "` | " + p.symbol + " | ?"), std::string::npos)
            << p.name << " is not declared";
    expectBlock(std::string(OMPL_SCOPE_SOURCE_DIR) + "/README.md", "<!-- scope-params:begin -->",
                "<!-- scope-params:end -->", table);
}
