/* The public headers: each compiles alone (one generated translation unit per header is linked
   into this executable, see headers.cmake), and none includes a private (detail/) header or a
   header that is not installed. */
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

namespace fs = std::filesystem;

namespace
{
    /** Public headers as paths relative to the source root ("ompl_scope/..."). */
    std::set<std::string> publicHeaders()
    {
        std::set<std::string> out;
        const fs::path root(OMPL_SCOPE_SOURCE_DIR);
        for (const auto &e : fs::recursive_directory_iterator(root / "ompl_scope"))
        {
            const std::string rel = fs::relative(e.path(), root).generic_string();
            if (e.is_regular_file() && e.path().extension() == ".h" && rel.find("/detail/") == std::string::npos)
                out.insert(rel);
        }
        return out;
    }
}  // namespace

TEST(PublicHeaders, EachHasItsOwnTranslationUnit)
{
    // The generated TUs come from a configure-time glob; a header added since needs a reconfigure,
    // which CONFIGURE_DEPENDS triggers on the next build.
    EXPECT_EQ((std::size_t)OMPL_SCOPE_PUBLIC_HEADER_COUNT, publicHeaders().size());
    EXPECT_GT(publicHeaders().size(), 30u);
}

TEST(PublicHeaders, IncludeOnlyPublicProjectHeaders)
{
    const std::set<std::string> pub = publicHeaders();
    const std::regex inc(R"(^\s*#\s*include\s*[<"](ompl_scope/[^>"]+)[>"])");
    std::size_t checked = 0;
    for (const auto &h : pub)
    {
        std::ifstream in(std::string(OMPL_SCOPE_SOURCE_DIR) + "/" + h);
        ASSERT_TRUE(in.good()) << h;
        std::string line;
        int no = 0;
        while (std::getline(in, line))
        {
            ++no;
            if (line.find("#") != std::string::npos && line.find("include") != std::string::npos)
            {
                EXPECT_EQ(line.find("detail/"), std::string::npos) << h << ":" << no << " includes a private header";
            }
            std::smatch m;
            if (!std::regex_search(line, m, inc))
                continue;
            ++checked;
            const std::string target = m[1];
            EXPECT_EQ(target.find("/detail/"), std::string::npos) << h << ":" << no << " includes private " << target;
            EXPECT_TRUE(pub.count(target)) << h << ":" << no << " includes " << target << ", not an installed header";
        }
    }
    EXPECT_GT(checked, 0u);
}
