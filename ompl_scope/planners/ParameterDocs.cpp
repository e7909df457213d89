#include "ompl_scope/planners/ParameterDocs.h"

#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/planners/ExplorationPlanner.h"

#include <map>
#include <sstream>

namespace ompl_scope
{
    namespace
    {
        // The one home of every planner parameter's meaning: "name" for every planner that declares
        // it, "planner.name" for one planner's own. The reasons for the defaults live beside each
        // planner's code (ScopePlanner.md, Fuel.md, Falcon.md), which refer to these names.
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
            {"d_prox",
             "D_prox: two activated nodes join one region only when closer than this on the skeleton (d_skel, m)"},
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
            {"approach_goal",
             "the goal the vehicle still closes in on stays usable inside min_goal_distance, so that it is reached (0: skipped as any near viewpoint)"},
            {"secondary_yaw",
             "secondary targets turn the viewpoint's yaw towards the activated nodes one hop on (0: the viewpoint's own yaw)"},
            {"viewpoint_tolerance",
             "a candidate's viewpoint: the quickest to reach of those with at least 1 - this of the most gain (0: the most gain)"},
            {"commit_radius",
             "the goal stands while its cluster, or the re-made cluster sharing at least half of its cells, offers a viewpoint this close to it (m; 0: while the cluster's id lives)"},
            {"sequence_length",
             "viewpoint sequence: score the n cheapest candidates by C_pos plus lookahead x the open path on through the others (below 2: the nearest other only)"},
            {"use_pir", "isolation priority (0: the \"w/o PIR\" ablation)"},
            {"use_rsp", "region-sequence planner (0: greedy, \"w/o RSP\")"},
            {"use_pp", "proximal planner (0: region-sequence planner every iteration, \"w/o PP\")"},
            {"graph", "skeleton, or gvd (the \"w/o SG\" ablation)"},
            {"trim_route",
             "cost and fly the route without skeleton nodes the vehicle sees past, and without the detour to the candidate node"},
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

        // SCOPE's parameters that the paper names without a value: our value's reason.
        const std::vector<PaperParameter> kScopePaper = {
            {"downsample", "N",
             "0.3 m coarse cells: the frontier stage's sample lattice, 27x fewer field reads, still finer than the "
             "0.6-1 m doors of the scenes"},
            {"d_thr", "d_thr", "half a 2 m corridor: one node per corridor width, about one node per m² of open floor"},
            {"d_conn", "d_conn",
             "reaches over a doorway (where the 26-neighbour rule gives no node) between nodes 1-1.5 m on each side"},
            {"theta_thr", "θ_thr",
             "drops near-parallel edges (a chain along a corridor, not a clique) but keeps a junction's branches"},
            {"min_clearance", "-", "a node must be a place the vehicle can occupy (at least radius + one voxel)"},
            {"d_init", "d_init",
             "frontier centroids sit within a few voxels of unknown space; 1 m tolerates curved frontier"},
            {"d_max", "D_max", "the sensor range: deeper unknown space is not told apart in one view"},
            {"d_prox", "D_prox", "about two rooms' half widths, so that regions stay local"},
            {"n_thr", "N_thr", "one crossing can be a grazing probe; two mean the nodes face the same unknown volume"},
            {"t_size", "T_size", "an 8-node region spans one or two views of the 5 m sensor"},
            {"alpha", "α", "two external connections halve S_iso"},
            {"beta", "β", "a region whose 8 probe directions are each 5 m deep (norm 14 m) gets S_iso of about 0.4"},
            {"iso_threshold", "S_iso threshold",
             "with α 0.5 and β 0.1: a region with no external connection and ‖D_avg‖ below 15 m, or one connection and "
             "‖D_avg‖ below 10 m, is a pocket to finish before leaving"},
            {"k", "k", "several start nodes, so that the search does not hang on one node behind a corner"},
            {"start_range", "sensing range", "the paper's \"within the sensing range\": the camera's 5 m"},
            {"assign_range", "-", "frontier farther than the sensor range from every node is not seen by a node"},
        };

        std::string cell(const std::string &s)
        {
            return s.empty() ? "-" : s;
        }
    }  // namespace

    std::string parameterMeaning(const std::string &planner, const std::string &param)
    {
        auto it = kMeanings.find(planner + "." + param);
        if (it == kMeanings.end())
            it = kMeanings.find(param);
        return it == kMeanings.end() ? std::string() : it->second;
    }

    const std::vector<PaperParameter> &scopePaperParameters()
    {
        return kScopePaper;
    }

    std::string scopeParameterTable(const PlannerRegistry &registry)
    {
        auto si =
            std::make_shared<ExplorationSpaceInformation>(makeExplorationStateSpace(Box3{{-1, -1, -1}, {1, 1, 1}}));
        const ompl::base::PlannerPtr scope = registry.allocate("scope", si);
        std::ostringstream out;
        out << "\n| parameter | paper | default | meaning | why this value |\n| --- | --- | --- | --- | --- |\n";
        for (const PaperParameter &p : kScopePaper)
            out << "| `" << p.name << "` | " << p.symbol << " | "
                << (scope->params().hasParam(p.name) ? cell(scope->params()[p.name].getValue()) : "?") << " | "
                << cell(parameterMeaning("scope", p.name)) << " | " << p.reason << " |\n";
        out << "\n";
        return out.str();
    }

    std::string parameterTable(const PlannerRegistry &registry, std::vector<std::string> *missing)
    {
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
                const std::string meaning = parameterMeaning(name, p);
                if (meaning.empty() && missing)
                    missing->push_back(name + "." + p);
                out << "| `" << p << "` | " << cell(gp.getValue()) << " | " << cell(gp.getRangeSuggestion()) << " | "
                    << (meaning.empty() ? "?" : meaning) << " |\n";
            }
            out << "\n";
        }
        return out.str();
    }
}  // namespace ompl_scope
