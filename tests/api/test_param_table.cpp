/* The parameter table of ompl_scope/README.md (between <!-- params:begin --> and
   <!-- params:end -->) is generated from every registered planner's declared parameters
   (params(): name, current value = default, getRangeSuggestion()) plus the one-line meanings
   below; this test fails when the two differ. Regenerate the block with
     OMPL_SCOPE_UPDATE_DOCS=1 build/bin/test_param_table
   (a new parameter also needs a meaning in kMeanings). */
#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/planners/ExplorationPlanner.h"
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

    /** Meaning per parameter name; "planner.name" overrides for one planner. */
    const std::map<std::string, std::string> kMeanings = {
        // ExplorationPlanner (every planner)
        {"replan_period", "replan at least this often (s)"},
        {"replan_before_end", "replan when the current trajectory has less than this left (s)"},
        // scope (ScopePlanner.md gives the reasons for the defaults)
        {"downsample", "N: the distance field is downsampled N times for node detection"},
        {"d_thr", "minimum distance between two skeleton nodes (m)"},
        {"d_conn", "longest skeleton edge (m)"},
        {"theta_thr", "smallest angle between a new edge and the node's other edges (deg)"},
        {"min_clearance", "nodes need at least this clearance (m)"},
        {"d_init", "probe entry tolerance: how far from a frontier a probe may start in known space (m)"},
        {"d_max", "D_max: depth of unknown space a probe measures (m)"},
        {"d_prox", "D_prox: radius of the proximal region analysis (m)"},
        {"n_thr", "N_thr: crossing probes that join two nodes into one region"},
        {"t_size", "T_size: largest region (nodes)"},
        {"alpha", "weight of external connections in S_iso"},
        {"beta", "weight of the unknown depth in S_iso (1/m)"},
        {"iso_threshold", "S_iso above which a region is an isolated pocket to finish first"},
        {"k", "start nodes: the k nearest visible nodes"},
        {"start_range", "start nodes lie within this distance (m)"},
        {"assign_range", "frontier samples are assigned to nodes within this distance (m)"},
        {"switch_margin", "cost cut of a candidate near the current goal (goal stability)"},
        {"min_goal_distance", "viewpoints closer than this to the vehicle are skipped (m)"},
        {"lookahead_graph",
         "lookahead legs at least d_skel between the candidate nodes less the viewpoints' offsets (0: straight lines)"},
        {"secondary_yaw",
         "secondary targets turn the viewpoint's yaw towards the activated nodes one hop on (0: the viewpoint's own yaw)"},
        {"yaw_time", "C_pos at least the turn to the viewpoint's yaw at yaw_rate_max (0: the paper's C_pos)"},
        {"viewpoint_tolerance",
         "a candidate's viewpoint: the quickest to reach of those with at least 1 - this of the most gain (0: the most gain)"},
        {"sequence_length",
         "viewpoint sequence: score the n cheapest candidates by C_pos plus lookahead x the open path on through the others (below 2: the nearest other only)"},
        {"last_leg_search",
         "with trim_route: a blocked last leg (candidate node to viewpoint) is costed and flown along the bounded A* path (0: the straight line)"},
        {"use_pir", "isolation priority (0: the \"w/o PIR\" ablation)"},
        {"use_rsp", "region-sequence planner (0: greedy, \"w/o RSP\")"},
        {"use_pp", "proximal planner (0: region-sequence planner every iteration, \"w/o PP\")"},
        {"goal_keep_radius",
         "keep the goal while a re-made cluster offers a viewpoint this close to it (m; 0: only while the target cluster keeps its id)"},
        {"graph", "skeleton, or gvd (the \"w/o SG\" ablation)"},
        {"trim_route",
         "cost and fly the route without skeleton nodes the vehicle sees past, and without the detour to the candidate node"},
        {"dither_goals",
         "commit on dithering: after this many goal changes within dither_radius without dither_gain of coverage, fly on to the current goal (0: off)"},
        {"dither_radius", "radius of a dithering area (m)"},
        {"dither_gain", "coverage that counts as progress over the dithering goals (m^3)"},
        {"lookahead",
         "weight of the flight after the viewpoint in the proximal cost (the sequence's open path, or the leg to the nearest other candidate; 0: the paper's one-step rule)"},
        // nearest_frontier, fuel, faep
        {"w_dir", "weight of the heading change in the cost (s/rad)"},
        {"min_candidate_dist", "viewpoints closer than this to the vehicle are skipped (m)"},
        {"refined_num", "most clusters in the local refinement"},
        {"refined_radius", "refinement stops after a cluster farther than this, once 2 are in (m)"},
        {"top_view_num", "most viewpoints per refined cluster"},
        {"max_decay", "refined viewpoints keep a gain above this fraction of the best"},
        {"periodic_replan", "full replan at least this often (s)"},
        {"covered_fraction", "loss of this fraction of the target cluster's cells triggers a replan"},
        {"astar_step", "A* lattice step of the path costs (m)"},
        {"astar_expansions", "A* expansion bound (FUEL's 1 ms budget as a count)"},
        {"astar_weight", "A* heuristic weight"},
        {"cost_yaw_rate", "yaw rate in the cost (rad/s); 0 = the vehicle's limit"},
        {"edge_weight", "weight of the map-edge distance term"},
        {"two_stage_yaw", "fly FAEP's two-stage yaw"},
        {"start_spin", "spin 360 deg before exploring"},
        // falcon (Falcon.md)
        {"cell_size", "edge of the xy cells of the zone decomposition (m)"},
        {"layers", "0: zones labelled in the slice at slice_z; n: n z-layers labelled in 3-D"},
        {"slice_z", "height of the labelled slice (m)"},
        {"ccl_step", "voxel stride of the connected-component labelling"},
        {"min_unknown_fraction", "an unknown zone needs this fraction of its cell's samples"},
        {"max_zones", "most zones per cell (the largest)"},
        {"hybrid_search_radius", "path-time costs within this distance, graph distance beyond (m)"},
        {"unknown_penalty", "cost factor of paths touching unknown space"},
        {"sop_cp_nodes", "coverage-path zones in the local sequential ordering"},
        {"sop_frontiers", "most frontiers in the local sequential ordering"},
        {"refine_num", "most clusters in the refinement"},
        {"refine_radius", "refinement stops after a cluster farther than this, once 2 are in (m)"},
        {"max_views", "most viewpoints per refined cluster"},
        {"view_decay", "refined viewpoints keep a gain above this fraction of the best"},
        {"yaw_acceleration", "yaw acceleration in the path-time cost (rad/s^2)"},
        {"free_expansions", "expansion bound of the 0.3 m known-free search"},
        {"refine_expansions", "expansion bound of each refinement edge search"},
        {"visited_radius", "viewpoints this close to a reached goal are not targeted again (m)"},
        {"coarse_expansions", "expansion bound of the 1 m known-free search"},
        // racer (Racer.md)
        {"grid_size", "edge of the level-1 hgrid cells in x and y (m)"},
        {"min_free", "a level-1 cell splits into four level-2 cells past this many free voxels"},
        {"min_unknown", "a cell is relevant while it holds this many unknown voxels (or a frontier)"},
        {"consistent_cost",
         "added to grid-tour arcs that keep the previous first / second cells or join level-1 siblings (a bonus when negative)"},
        {"consistent_cost2", "added to the straight-line grid-tour costs"},
        {"near_radius", "vehicle-to-cell grid costs use the A* length within this distance (m)"},
        // oracle
        {"viewpoint_spacing", "spacing of candidate viewpoints (m); the path lattice is twice as fine"},
        {"yaw_count", "yaws tried per candidate position"},
        {"cover_fraction", "the set cover stops at this fraction of the observable blocks"},
        {"min_gain", "viewpoints adding fewer new blocks are not taken"},
        {"margin", "extra clearance over the vehicle radius on the truth (m)"},
    };

    std::string cell(const std::string &s)
    {
        return s.empty() ? "-" : s;
    }

    /** The generated block (markers excluded); missing collects parameters without a meaning. */
    std::string generateTable(std::vector<std::string> &missing)
    {
        const PlannerRegistry registry = PlannerRegistry::builtin();
        auto si =
            std::make_shared<ExplorationSpaceInformation>(makeExplorationStateSpace(Box3{{-1, -1, -1}, {1, 1, 1}}));
        std::ostringstream out;
        out << "\n";
        for (const std::string &name : registry.names())
        {
            const ompl::base::PlannerPtr planner = registry.allocate(name, si);
            out << "#### `" << name << "`" << (planner->getName() == name ? "" : " (" + planner->getName() + ")")
                << "\n\n"
                << "| parameter | default | range | meaning |\n| --- | --- | --- | --- |\n";
            std::vector<std::string> params;
            planner->params().getParamNames(params);
            for (const std::string &p : params)
            {
                const ompl::base::GenericParam &gp = planner->params()[p];
                auto it = kMeanings.find(name + "." + p);
                if (it == kMeanings.end())
                    it = kMeanings.find(p);
                if (it == kMeanings.end())
                    missing.push_back(name + "." + p);
                out << "| `" << p << "` | " << cell(gp.getValue()) << " | " << cell(gp.getRangeSuggestion()) << " | "
                    << (it == kMeanings.end() ? "?" : it->second) << " |\n";
            }
            out << "\n";
        }
        return out.str();
    }
}  // namespace

TEST(ParamTable, EveryParameterHasAMeaning)
{
    std::vector<std::string> missing;
    generateTable(missing);
    std::string list;
    for (const auto &m : missing)
        list += " " + m;
    EXPECT_TRUE(missing.empty()) << "add a meaning to kMeanings in tests/api/test_param_table.cpp for:" << list;
}

TEST(ParamTable, ReadmeMatchesDeclaredParameters)
{
    std::vector<std::string> missing;
    const std::string table = generateTable(missing);
    const std::string path = std::string(OMPL_SCOPE_SOURCE_DIR) + "/ompl_scope/README.md";
    std::ifstream in(path);
    ASSERT_TRUE(in.good()) << path;
    std::stringstream ss;
    ss << in.rdbuf();
    std::string doc = ss.str();
    const auto b = doc.find(kBegin), e = doc.find(kEnd);
    ASSERT_NE(b, std::string::npos) << path << " has no " << kBegin;
    ASSERT_NE(e, std::string::npos) << path << " has no " << kEnd;
    ASSERT_LT(b, e);
    const std::size_t from = b + std::string(kBegin).size();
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
