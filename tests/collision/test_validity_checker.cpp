/* Unit tests of collision/MapValidityChecker and MapMotionValidator on the exploration space. */
#include "ompl_scope/collision/MapValidityChecker.h"
#include "ompl_scope/collision/StateSpace.h"
#include "ompl_scope/mapping/Stencil.h"

#include <gtest/gtest.h>
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>

#include <random>
#include <sstream>

using namespace ompl_scope;
namespace ob = ompl::base;

namespace
{
    void fill(ExplorationMap &m, Voxel v)
    {
        const GridGeometry &g = m.geometry();
        for (std::size_t i = 0; i < g.size(); ++i)
            m.set(g.cellOfIndex(i), v);
    }

    // Map, mirror, space information and checker, kept together.
    struct World
    {
        Box3 bounds;
        ExplorationMap map;
        OctomapMirror mirror;
        ob::SpaceInformationPtr si;
        std::shared_ptr<MapValidityChecker> checker;
        World(const Box3 &b, double radius, double res = 0.1)
          : bounds(b)
          , map(GridGeometry::fromBox(b, res), b)
          , mirror(map)
          , si(std::make_shared<ob::SpaceInformation>(makeExplorationStateSpace(b)))
        {
            checker = std::make_shared<MapValidityChecker>(si, map, mirror, radius);
            si->setStateValidityChecker(checker);
            si->setup();
        }
        void commit() { mirror.apply(map.commit()); }
        bool valid(const Eigen::Vector3d &p) const
        {
            ob::ScopedState<> s(si);
            setState(s.get(), p, 0.3);
            return checker->isValid(s.get());
        }
    };

    const Box3 kSmall{{0, 0, 0}, {4, 4, 2}};
}  // namespace

TEST(StateSpace, RoundTripsPositionAndYaw)
{
    auto space = makeExplorationStateSpace(kSmall);
    ob::ScopedState<> s(space);
    setState(s.get(), Eigen::Vector3d(1, 2, 0.5), 0.7);
    EXPECT_EQ(statePosition(s.get()), Eigen::Vector3d(1, 2, 0.5));
    EXPECT_DOUBLE_EQ(stateYaw(s.get()), 0.7);
    EXPECT_TRUE(space->satisfiesBounds(s.get()));
    setState(s.get(), Eigen::Vector3d(5, 2, 0.5), 0.7);
    EXPECT_FALSE(space->satisfiesBounds(s.get()));
}

TEST(MapValidityChecker, SphereNextToAnOccupiedVoxel)
{
    World w(kSmall, 0.2);
    fill(w.map, Voxel::Free);
    w.map.set(Cell(20, 20, 10), Voxel::Occupied);  // box [2.0, 2.1] x [2.0, 2.1] x [1.0, 1.1]
    w.commit();
    const double r = w.checker->radius();
    EXPECT_EQ(r, 0.2);
    EXPECT_EQ(w.checker->resolution(), 0.1);
    for (const Eigen::Vector3d dir :
         {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, -1)})
    {
        const Eigen::Vector3d face = Eigen::Vector3d(2.05, 2.05, 1.05) + 0.05 * dir;
        for (double d : {0.0, 0.05, 0.1, 0.15, 0.19})
        {
            EXPECT_FALSE(w.valid(face + d * dir)) << dir.transpose() << " d " << d;
            EXPECT_FALSE(w.checker->isFreeInGrid(face + d * dir));
        }
        for (double d : {r + 0.1 + 1e-3, 0.45, 0.6})
        {
            EXPECT_TRUE(w.valid(face + d * dir)) << dir.transpose() << " d " << d;
            EXPECT_TRUE(w.checker->isFreeInGrid(face + d * dir));
        }
    }
    // Valid states went through FCL.
    const std::size_t q = w.checker->fclQueries();
    EXPECT_TRUE(w.checker->isValid(Eigen::Vector3d(1.0, 1.0, 1.0)));
    EXPECT_EQ(w.checker->fclQueries(), q + 1);
    // A grid-rejected state needs no FCL query.
    EXPECT_FALSE(w.checker->isValid(Eigen::Vector3d(2.05, 2.05, 1.05)));
    EXPECT_EQ(w.checker->fclQueries(), q + 1);
}

TEST(MapValidityChecker, FclCatchesAnOccupiedVoxelOnItsOwn)
{
    // The checker's map says all free, but its mirror holds an occupied voxel (from another map
    // with the same geometry): only the FCL query can reject, so this exercises that path.
    World w(kSmall, 0.2);
    fill(w.map, Voxel::Free);
    w.commit();
    ExplorationMap other(w.map.geometry(), kSmall);
    OctomapMirror otherMirror(other);
    other.set(Cell(20, 20, 10), Voxel::Occupied);
    otherMirror.apply(other.commit());
    MapValidityChecker fclOnly(w.si, w.map, otherMirror, 0.2);
    const std::size_t q0 = fclOnly.fclQueries();
    for (const Eigen::Vector3d dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, 1)})
    {
        const Eigen::Vector3d face = Eigen::Vector3d(2.05, 2.05, 1.05) + 0.05 * dir;
        for (double d : {0.0, 0.1, 0.18})
            EXPECT_FALSE(fclOnly.isValid(face + d * dir)) << dir.transpose() << " d " << d;
        for (double d : {0.3 + 1e-3, 0.6})
            EXPECT_TRUE(fclOnly.isValid(face + d * dir)) << dir.transpose() << " d " << d;
        EXPECT_TRUE(fclOnly.isFreeInGrid(face));  // the grid alone would accept it
    }
    EXPECT_EQ(fclOnly.fclQueries(), q0 + 15);
    // The mirror grows after the checker was built: the FCL object is refreshed.
    other.set(Cell(10, 10, 10), Voxel::Occupied);
    otherMirror.apply(other.commit());
    EXPECT_FALSE(fclOnly.isValid(Eigen::Vector3d(1.05, 1.05, 1.05)));
    EXPECT_TRUE(fclOnly.isValid(Eigen::Vector3d(1.05, 1.5, 1.05)));
}

TEST(MapValidityChecker, FclAgreesWithTheGridOnAnUnalignedOrigin)
{
    // Map origin not a multiple of the resolution: dense cells and OctoMap voxels do not line up.
    const Box3 b{{-0.05, -0.05, -0.05}, {3.95, 3.95, 1.95}};
    World w(b, 0.2);
    fill(w.map, Voxel::Free);
    const Cell c(20, 20, 10);  // box [1.95, 2.05]^2 x [0.95, 1.05]
    w.map.set(c, Voxel::Occupied);
    w.commit();
    int disagree = 0;
    for (const Eigen::Vector3d dir : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                      Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1)})
    {
        const Eigen::Vector3d p = w.map.geometry().center(c) + (0.05 + 0.22) * dir;  // 0.22 from the face
        EXPECT_TRUE(w.checker->isFreeInGrid(p));
        disagree += !w.checker->isValid(p);
    }
    if (disagree)
        FAIL() << "BUG (lead): with a map origin that is not a multiple of the resolution the OctoMap mirror's "
                  "voxels are offset from the dense cells, so FCL rejects "
               << disagree << " of 6 states 0.22 m from an occupied cell (radius 0.2)";
}

TEST(MapValidityChecker, UnknownAndOutsideAreInvalid)
{
    World w(kSmall, 0.2);
    fill(w.map, Voxel::Free);
    w.map.set(Cell(30, 30, 10), Voxel::Unknown);  // box [3.0, 3.1] x [3.0, 3.1] x [1.0, 1.1]
    w.commit();
    EXPECT_FALSE(w.valid({3.05, 3.05, 1.05}));
    EXPECT_FALSE(w.valid({3.05, 2.85, 1.05}));  // 0.15 from the unknown cell
    EXPECT_TRUE(w.valid({3.05, 2.65, 1.05}));   // 0.35
    // Outside the map, and inside but within the radius of the map's edge.
    EXPECT_FALSE(w.valid({-0.5, 1.0, 1.0}));
    EXPECT_FALSE(w.valid({1.0, 4.3, 1.0}));
    EXPECT_FALSE(w.valid({1.0, 1.0, 0.15}));
    EXPECT_TRUE(w.valid({1.0, 1.0, 0.25}));
    // An all-unknown map is invalid everywhere.
    World u(kSmall, 0.2);
    EXPECT_FALSE(u.valid({2.0, 2.0, 1.0}));
}

TEST(MapMotionValidator, CatchesAOneVoxelWallThatTheDefaultResolutionMisses)
{
    // A 30 m long corridor: OMPL's default validity resolution is 1% of the space extent
    // (about 0.31 m here), coarser than the band a 0.1 m wall blocks for a 0.05 m sphere (0.2 m).
    const Box3 b{{0, 0, 0}, {30, 2, 2}};
    World w(b, 0.05);
    fill(w.map, Voxel::Free);
    for (int z = 0; z < 20; ++z)
        for (int y = 0; y < 20; ++y)
            w.map.set(Cell(150, y, z), Voxel::Occupied);  // x in [15.0, 15.1]
    w.commit();
    const double longest = w.si->getStateSpace()->getLongestValidSegmentLength();
    ASSERT_GT(longest, 0.25);
    // Two checks in the default validator: the end and the midpoint, both past the band
    // [14.95, 15.15] except the start, which is before it.
    const double D = 1.9 * longest;
    const Eigen::Vector3d a(14.93, 1.0, 1.0), bb = a + Eigen::Vector3d(D, 0, 0);
    ASSERT_GT(a.x() + D / 2, 15.16);
    ob::ScopedState<> s1(w.si), s2(w.si);
    setState(s1.get(), a, 0.0);
    setState(s2.get(), bb, 0.0);
    ASSERT_TRUE(w.si->isValid(s1.get()));
    ASSERT_TRUE(w.si->isValid(s2.get()));
    ob::DiscreteMotionValidator discrete(w.si);
    EXPECT_TRUE(discrete.checkMotion(s1.get(), s2.get())) << "the default validator should miss the wall";
    MapMotionValidator ours(w.si, w.checker);
    EXPECT_FALSE(ours.checkMotion(s1.get(), s2.get()));
    std::pair<ob::State *, double> last(w.si->allocState(), -1.0);
    EXPECT_FALSE(ours.checkMotion(s1.get(), s2.get(), last));
    EXPECT_GE(last.second, 0.0);
    EXPECT_LE(last.second * D, 14.95 - a.x() + 1e-9);
    EXPECT_TRUE(w.checker->isValid(statePosition(last.first)));
    w.si->freeState(last.first);
    // A motion that does not cross the wall is valid for both.
    setState(s2.get(), Eigen::Vector3d(10.0, 1.5, 0.7), 1.0);
    EXPECT_TRUE(ours.checkMotion(s1.get(), s2.get()));
    EXPECT_EQ(ours.getValidMotionCount(), 1u);
    EXPECT_EQ(ours.getInvalidMotionCount(), 2u);
}

TEST(MapValidityChecker, SegmentFreeInGridAgreesWithSegmentValid)
{
    World w(kSmall, 0.2);
    const GridGeometry &g = w.map.geometry();
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    fill(w.map, Voxel::Free);
    // A few obstacle and unknown blocks.
    for (int k = 0; k < 12; ++k)
    {
        const Cell lo(int(u(rng) * 36), int(u(rng) * 36), int(u(rng) * 16));
        const Voxel v = k % 3 == 0 ? Voxel::Unknown : Voxel::Occupied;
        for (int z = lo.z(); z < lo.z() + 3; ++z)
            for (int y = lo.y(); y < lo.y() + 3; ++y)
                for (int x = lo.x(); x < lo.x() + 3; ++x)
                    w.map.set(Cell(x, y, z), v);
    }
    w.commit();
    w.map.trackClearance(0.2);
    std::string centreBug;
    for (bool centres : {false, true})
    {
        int disagree = 0, unsafe = 0, freeCount = 0, n = 0;
        std::string first;
        for (int t = 0; t < 600; ++t)
        {
            Eigen::Vector3d a(0.3 + 3.4 * u(rng), 0.3 + 3.4 * u(rng), 0.3 + 1.4 * u(rng));
            Eigen::Vector3d b = a + Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, 0.5 * (u(rng) - 0.5)) * 2.0;
            if (centres)
            {
                a = w.checker->snapToCell(a);
                b = w.checker->snapToCell(b);
                ASSERT_EQ(g.center(g.cellOf(a)), a);
            }
            const bool grid = w.checker->segmentFreeInGrid(a, b), full = w.checker->segmentValid(a, b);
            ++n;
            freeCount += full;
            if (grid != full)
            {
                ++disagree;
                unsafe += grid;
                if (first.empty())
                {
                    std::ostringstream os;
                    os << "(" << a.transpose() << ") -> (" << b.transpose() << "): segmentFreeInGrid " << grid
                       << ", segmentValid " << full;
                    first = os.str();
                }
            }
        }
        EXPECT_GT(freeCount, n / 5);
        EXPECT_LT(freeCount, n - n / 5);
        if (!centres)
            EXPECT_EQ(disagree, 0) << "arbitrary ends, first: " << first;
        else if (disagree > 0)
        {
            std::ostringstream os;
            os << disagree << " of " << n << " cell-centre segments disagree (" << unsafe
               << " accepted by the grid test only), e.g. " << first;
            centreBug = os.str();
        }
    }
    // A case (on this map) where the grid test accepts what segmentValid rejects: the unsafe side.
    {
        const Eigen::Vector3d a(1.05, 1.85, 1.05), b(1.45, 2.25, 1.55);
        if (w.checker->segmentFreeInGrid(a, b) && !w.checker->segmentValid(a, b))
            centreBug +=
                "; unsafe: (1.05 1.85 1.05) -> (1.45 2.25 1.55) accepted by segmentFreeInGrid, rejected by "
                "segmentValid";
    }
    if (!centreBug.empty())
        FAIL() << "BUG (lead): segmentFreeInGrid with cell-centre ends checks the centres of the cells the "
                  "sample points fall in, up to half a cell off the segment: "
               << centreBug;
}

TEST(MapValidityChecker, SearchStartEscapesAnInvalidStartWithinTheEscapeDistance)
{
    World w(kSmall, 0.2);
    fill(w.map, Voxel::Free);
    w.map.set(Cell(20, 20, 10), Voxel::Occupied);  // box [2.0, 2.1] x [2.0, 2.1] x [1.0, 1.1]
    w.commit();
    // A free start in a free neighbourhood: the centre of its own cell.
    const Eigen::Vector3d far(1.02, 1.03, 1.04);
    ASSERT_TRUE(w.checker->searchStart(far).has_value());
    EXPECT_TRUE(w.checker->searchStart(far)->isApprox(w.checker->snapToCell(far)));
    // 0.15 m from the voxel's face: the sphere touches it, so the start is invalid.
    const Eigen::Vector3d p(1.85, 2.05, 1.05);
    ASSERT_FALSE(w.checker->isFreeInGrid(p));
    const auto s = w.checker->searchStart(p);
    ASSERT_TRUE(s.has_value());
    EXPECT_TRUE(w.checker->isFreeInGrid(*s));
    EXPECT_LE((*s - p).norm(), 0.3);
    // Nearest: the first free cell centre away from the voxel (sphere edge beyond x = 2.0 - 0.2).
    EXPECT_NEAR(s->x(), 1.75, 1e-9);
    // Nothing free within the escape distance: no start.
    EXPECT_FALSE(w.checker->searchStart(p, 0.05).has_value());
    // The checker's own escape distance is the one searchStart(p) uses.
    EXPECT_DOUBLE_EQ(w.checker->escapeDistance(), 0.3);
    w.checker->setEscapeDistance(0.05);
    EXPECT_FALSE(w.checker->searchStart(p).has_value());
    w.checker->setEscapeDistance(0.3);
    World u(kSmall, 0.2);  // all unknown
    EXPECT_FALSE(u.checker->searchStart(far).has_value());
}

// The swept sphere, not only samples of it: a corner 0.1985 m from the segment (the vehicle's
// 0.2 m sphere overlaps it over 4.9 cm of the way) lies between two samples 5 cm apart, each
// 0.2001 m from it. Found as a 1.5 mm ground-truth graze of a FAEP run on octa_maze (seed 6).
TEST(MapValidityChecker, SegmentTestCoversTheSphereBetweenSamples)
{
    World w(kSmall, 0.2);
    fill(w.map, Voxel::Free);
    w.map.set(Cell(20, 20, 10), Voxel::Occupied);  // vertical edge at x = y = 2.0, z in [1.0, 1.1]
    w.commit();
    const Eigen::Vector3d corner(2.0, 2.0, 1.05), away = Eigen::Vector3d(-1, -1, 0).normalized();
    const Eigen::Vector3d along = Eigen::Vector3d(1, -1, 0).normalized();
    const Eigen::Vector3d mid = corner + 0.1985 * away;
    const Eigen::Vector3d a = mid - 0.075 * along, b = mid + 0.075 * along;  // 3 steps: samples at +-0.025
    ASSERT_TRUE(w.checker->isFreeInGrid(mid - 0.025 * along));
    ASSERT_TRUE(w.checker->isFreeInGrid(mid + 0.025 * along));
    ASSERT_FALSE(w.checker->isFreeInGrid(mid));
    EXPECT_FALSE(w.checker->segmentFreeInGrid(a, b));
    EXPECT_FALSE(w.checker->segmentValid(a, b));
    // 0.21 m away the capsule is clear, and the test says so.
    const Eigen::Vector3d mid2 = corner + 0.21 * away;
    EXPECT_TRUE(w.checker->segmentFreeInGrid(mid2 - 0.075 * along, mid2 + 0.075 * along));
    EXPECT_TRUE(w.checker->segmentValid(mid2 - 0.075 * along, mid2 + 0.075 * along));
}

// A diagonal lattice step between two safe centres whose capsule touches a cell neither sphere
// does. Cell-box distances on the lattice come in steps of half a cell, so at r = 0.2 m and 0.1 m
// cells there is no such cell; at r = 0.15 m (2-D diagonal) and 0.25 m (3-D diagonal) there are.
TEST(MapValidityChecker, DiagonalLatticeStepChecksTheCellsBetweenTheCentres)
{
    for (const double r : {0.15, 0.2, 0.25})
        for (const Cell d : {Cell(1, 0, 0), Cell(0, 0, -1)})
            EXPECT_TRUE(stepStencil(d, r, 0.1, sphereStencil(r, 0.1)).empty()) << r;
    EXPECT_TRUE(stepStencil(Cell(1, 1, 0), 0.2, 0.1, sphereStencil(0.2, 0.1)).empty());
    EXPECT_TRUE(stepStencil(Cell(1, -1, 1), 0.2, 0.1, sphereStencil(0.2, 0.1)).empty());
    for (const auto &[r, d] : {std::make_pair(0.15, Cell(1, 1, 0)), std::make_pair(0.25, Cell(1, -1, 1))})
    {
        const auto extra = stepStencil(d, r, 0.1, sphereStencil(r, 0.1));
        ASSERT_FALSE(extra.empty()) << r;
        World w(kSmall, r);
        w.map.trackClearance(r);
        fill(w.map, Voxel::Free);
        const Cell c(20, 20, 10);
        w.map.set(Cell(c + extra.front()), Voxel::Occupied);
        w.commit();
        const GridGeometry &g = w.map.geometry();
        ASSERT_TRUE(w.map.cellSafe(c));
        ASSERT_TRUE(w.map.cellSafe(Cell(c + d)));
        EXPECT_FALSE(w.checker->segmentFreeInGrid(g.center(c), g.center(Cell(c + d))));
        EXPECT_FALSE(w.checker->segmentFreeInGrid(g.center(Cell(c - d)), g.center(Cell(c + 2 * d))));
        // The same capsule sampled densely agrees: it does touch the cell.
        bool touched = false;
        for (int i = 0; i <= 1000; ++i)
            touched =
                touched || !w.map.sphereFree(g.center(c) + (g.center(Cell(c + d)) - g.center(c)) * (i / 1000.0), r);
        EXPECT_TRUE(touched);
    }
}
