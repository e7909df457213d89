/* Unit tests of mapping/Esdf's storage on the free cells' box: distances identical, cell for cell,
   to a DynamicEDT3D over the whole map fed the same updates, and changedBox() covering every
   change, over random sequences of updates that free cells outside the box, occupy and forget,
   while the columns away from the changes are packed and unpacked. */
#include "ompl_scope/mapping/Esdf.h"

#include <dynamicEDT3D/dynamicEDT3D.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace ompl_scope;

namespace
{
    // The whole-map field: DynamicEDT3D over every cell of the map, non-free cells as obstacles.
    class WholeField
    {
    public:
        WholeField(const ExplorationMap &m, double maxDist) : map_(m), maxDist_(maxDist)
        {
            const GridGeometry &g = m.geometry();
            const int c = (int)std::ceil(maxDist / g.res) + 1;
            edt_ = std::make_unique<DynamicEDT3D>(c * c);
            bool ***grid = new bool **[g.dims.x()];
            for (int x = 0; x < g.dims.x(); ++x)
            {
                grid[x] = new bool *[g.dims.y()];
                for (int y = 0; y < g.dims.y(); ++y)
                {
                    grid[x][y] = new bool[g.dims.z()];
                    for (int z = 0; z < g.dims.z(); ++z)
                        grid[x][y][z] = m.state(Cell(x, y, z)) != Voxel::Free;
                }
            }
            edt_->initializeMap(g.dims.x(), g.dims.y(), g.dims.z(), grid);
            edt_->update(true);
        }
        void update(const MapUpdate &u)
        {
            for (std::size_t i : u.changed)
            {
                const Cell c = map_.geometry().cellOfIndex(i);
                if (map_.state(i) == Voxel::Free)
                    edt_->clearCell(c.x(), c.y(), c.z());
                else
                    edt_->occupyCell(c.x(), c.y(), c.z());
            }
            edt_->update(true);
        }
        double distance(const Cell &c) const
        {
            if (!map_.geometry().inside(c))
                return 0.0;
            const float d = edt_->getDistance(c.x(), c.y(), c.z());
            return d < 0 ? 0.0 : std::min<double>(d * map_.geometry().res, maxDist_);
        }

    private:
        const ExplorationMap &map_;
        double maxDist_;
        std::unique_ptr<DynamicEDT3D> edt_;
    };

    // One frame of random changes around a cursor that walks through the map as a sensor would
    // (and now and then jumps): a free blob, often reaching past what is free so far, obstacles
    // sprinkled into it and around it, and some cells forgotten (back to unknown).
    void randomFrame(std::mt19937 &rng, ExplorationMap &m, Cell &cursor)
    {
        const Cell d = m.geometry().dims;
        auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
        const Cell jump = uni(0, 7) == 0 ? Cell(uni(-60, 60), uni(-60, 60), uni(-10, 10)) :
                                           Cell(uni(-12, 12), uni(-12, 12), uni(-3, 3));
        cursor = (cursor + jump).cwiseMax(Cell::Zero()).cwiseMin(d - Cell::Ones());
        const Cell lo = cursor - Cell(uni(0, 10), uni(0, 10), uni(0, 5));
        const Cell hi = cursor + Cell(uni(0, 10), uni(0, 10), uni(0, 5));
        for (int x = std::max(0, lo.x()); x <= std::min(d.x() - 1, hi.x()); ++x)
            for (int y = std::max(0, lo.y()); y <= std::min(d.y() - 1, hi.y()); ++y)
                for (int z = std::max(0, lo.z()); z <= std::min(d.z() - 1, hi.z()); ++z)
                    m.set(Cell(x, y, z), uni(0, 9) == 0 ? Voxel::Occupied : Voxel::Free);
        for (int k = 0; k < 40; ++k)
        {
            const Cell c = (cursor + Cell(uni(-15, 15), uni(-15, 15), uni(-6, 6)))
                               .cwiseMax(Cell::Zero())
                               .cwiseMin(d - Cell::Ones());
            const int r = uni(0, 2);
            m.set(c, r == 0 ? Voxel::Occupied : r == 1 ? Voxel::Unknown : Voxel::Free);
        }
    }

    // A few cells toggled between free and occupied near a cursor that walks through a map that is
    // already mostly free: each change sends its waves the whole saturation distance out.
    void pokeFrame(std::mt19937 &rng, ExplorationMap &m, Cell &cursor)
    {
        const Cell d = m.geometry().dims;
        auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
        cursor = (cursor + Cell(uni(-8, 8), uni(-8, 8), 0)).cwiseMax(Cell::Constant(2)).cwiseMin(d - Cell::Constant(3));
        for (int k = 0; k < 3; ++k)
        {
            const Cell c =
                (cursor + Cell(uni(-2, 2), uni(-2, 2), uni(-2, 2))).cwiseMax(Cell::Zero()).cwiseMin(d - Cell::Ones());
            m.set(c, m.state(c) == Voxel::Free ? Voxel::Occupied : Voxel::Free);
        }
    }

    // Feeds u to both fields; the number of cells where their distances differ.
    int applyBoth(const MapUpdate &u, Esdf &esdf, WholeField &whole, const GridGeometry &g)
    {
        esdf.update(u);
        whole.update(u);
        int mismatches = 0;
        for (std::size_t i = 0; i < g.size(); ++i)
            mismatches += esdf.distance(g.cellOfIndex(i)) != whole.distance(g.cellOfIndex(i));
        return mismatches;
    }

    std::vector<double> wholeDistances(const WholeField &f, const GridGeometry &g)
    {
        std::vector<double> d(g.dims.prod());
        for (std::size_t i = 0; i < d.size(); ++i)
            d[i] = f.distance(g.cellOfIndex(i));
        return d;
    }

    // Drives frames through both fields; a preFrames > 0 starts the fields on a map that already
    // has free cells (reset() from the map's state).
    void compareFields(unsigned seed, int preFrames, int frames, double maxDist, double hysteresis = 1.0,
                       bool poke = false)
    {
        const GridGeometry g = GridGeometry::fromBox(Box3{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(16, 12, 2.5)}, 0.1);
        ExplorationMap m(g, g.bounds());
        std::mt19937 rng(seed);
        Cell cursor = g.dims / 2;
        for (int f = 0; f < preFrames; ++f)
            randomFrame(rng, m, cursor);
        if (poke)
            for (int x = 5; x < g.dims.x() - 5; ++x)
                for (int y = 5; y < g.dims.y() - 5; ++y)
                    for (int z = 3; z < g.dims.z() - 3; ++z)
                        m.set(Cell(x, y, z), Voxel::Free);
        m.commit();
        Esdf esdf(m, maxDist, hysteresis);
        WholeField whole(m, maxDist);
        std::vector<double> before = wholeDistances(whole, g);
        int grown = 0, packedFrames = 0, unpacked = 0, lastPacked = 0;
        CellBox stored = esdf.storedBox();
        for (int f = 0; f < frames; ++f)
        {
            if (poke)
                pokeFrame(rng, m, cursor);
            else
                randomFrame(rng, m, cursor);
            const MapUpdate &u = m.commit();
            esdf.update(u);
            whole.update(u);
            const std::vector<double> after = wholeDistances(whole, g);
            int mismatches = 0, uncovered = 0;
            for (std::size_t i = 0; i < after.size(); ++i)
            {
                const Cell c = g.cellOfIndex(i);
                mismatches += esdf.distance(c) != after[i];
                uncovered += after[i] != before[i] && !esdf.changedBox().contains(c);
            }
            EXPECT_EQ(mismatches, 0) << "seed " << seed << " frame " << f;
            EXPECT_EQ(uncovered, 0) << "seed " << seed << " frame " << f;
            EXPECT_EQ(esdf.distance(Cell(-1, 0, 0)), 0.0);
            EXPECT_EQ(esdf.distance(g.dims), 0.0);
            if ((esdf.storedBox().min.array() != stored.min.array()).any() ||
                (esdf.storedBox().max.array() != stored.max.array()).any())
                ++grown;
            stored = esdf.storedBox();
            before = after;
            const int packedNow = esdf.columnCounts()[1];
            packedFrames += packedNow > 0;
            unpacked += packedNow < lastPacked;
            lastPacked = packedNow;
        }
        // Columns were packed away from the changes and unpacked when the changes came back.
        EXPECT_GE(packedFrames, frames / 4) << "seed " << seed;
        EXPECT_GE(unpacked, 1) << "seed " << seed;
        // The sequence must have exercised growth, and the field stayed off unknown space early.
        if (!poke)
            EXPECT_GE(grown, 2) << "seed " << seed;
    }
}  // namespace

TEST(EsdfBox, IdenticalToTheWholeMapFieldFromAnUnknownMap)
{
    for (unsigned seed = 1; seed <= 3; ++seed)
        compareFields(seed, 0, 25, 1.0);
}

TEST(EsdfBox, IdenticalToTheWholeMapFieldFromAPartlyKnownMap)
{
    compareFields(7, 3, 20, 2.0);
}

TEST(EsdfBox, IdenticalToTheWholeMapFieldWhenTheLiveWindowMovesEveryFrame)
{
    // No hysteresis: the window of live columns follows every update, and each update's waves
    // run the whole saturation distance through free space.
    for (unsigned seed = 11; seed <= 12; ++seed)
        compareFields(seed, 0, 40, 1.0, 0.0, true);
    compareFields(13, 0, 30, 0.5, 0.0, true);
    compareFields(14, 4, 25, 1.0, 0.0);
}

TEST(EsdfBox, AFocusHoldsTheLiveWindowWhileTheChangesSwingInsideIt)
{
    // A sensor turning on the spot: its changes swing from one side of the focus to the other;
    // the live window covers the focus, so no column is packed or unpacked after the first frame.
    const GridGeometry g = GridGeometry::fromBox(Box3{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(24, 24, 2.5)}, 0.1);
    ExplorationMap m(g, g.bounds());
    for (int x = 5; x < g.dims.x() - 5; ++x)
        for (int y = 5; y < g.dims.y() - 5; ++y)
            for (int z = 3; z < g.dims.z() - 3; ++z)
                m.set(Cell(x, y, z), Voxel::Free);
    m.commit();
    Esdf esdf(m, 1.0);
    WholeField whole(m, 1.0);
    esdf.setFocus(CellBox{Cell(70, 70, 0), Cell(110, 110, 24)});
    std::mt19937 rng(5);
    Eigen::Vector2i counts(-1, -1);
    for (int f = 0; f < 12; ++f)
    {
        Cell cursor(f % 2 ? 74 : 106, f % 3 ? 76 : 104, 12);
        pokeFrame(rng, m, cursor);
        const MapUpdate &u = m.commit();
        const int mismatches = applyBoth(u, esdf, whole, g);
        EXPECT_EQ(mismatches, 0) << "frame " << f;
        if (f > 0)
            EXPECT_EQ(esdf.columnCounts(), counts) << "frame " << f;
        counts = esdf.columnCounts();
    }
    EXPECT_GT(counts[1], 0);  // the far columns are packed
}

TEST(EsdfBox, IdenticalOnSolidFreeBlocks)
{
    // Block faces: the nearest obstacle of a face cell is the unknown cell just outside it.
    const GridGeometry g = GridGeometry::fromBox(Box3{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(12, 12, 2.5)}, 0.1);
    ExplorationMap m(g, g.bounds());
    Esdf esdf(m, 0.5);
    WholeField whole(m, 0.5);
    const Cell lo[3] = {Cell(40, 40, 5), Cell(52, 44, 8), Cell(10, 90, 0)};
    const Cell hi[3] = {Cell(50, 50, 15), Cell(70, 47, 9), Cell(30, 100, 24)};
    for (int b = 0; b < 3; ++b)
    {
        for (int x = lo[b].x(); x <= hi[b].x(); ++x)
            for (int y = lo[b].y(); y <= hi[b].y(); ++y)
                for (int z = lo[b].z(); z <= hi[b].z(); ++z)
                    m.set(Cell(x, y, z), Voxel::Free);
        const MapUpdate &u = m.commit();
        const int mismatches = applyBoth(u, esdf, whole, g);
        EXPECT_EQ(mismatches, 0) << "block " << b;
    }
    EXPECT_NEAR(esdf.distance(Cell(50, 42, 10)), 0.1, 1e-6);
}

TEST(EsdfBox, StoresOnlyTheFreeCellsBoxWithSlack)
{
    const GridGeometry g = GridGeometry::fromBox(Box3{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(20, 20, 4)}, 0.1);
    ExplorationMap m(g, g.bounds());
    Esdf esdf(m);
    EXPECT_TRUE(esdf.storedBox().empty());
    EXPECT_EQ(esdf.distance(Cell(100, 100, 20)), 0.0);
    for (int x = 95; x <= 105; ++x)
        for (int y = 95; y <= 105; ++y)
            for (int z = 15; z <= 25; ++z)
                m.set(Cell(x, y, z), Voxel::Free);
    esdf.update(m.commit());
    // 11 free cells per axis, 0.5 m of slack each side, one shell cell: 23 cells per axis.
    const CellBox b = esdf.storedBox();
    EXPECT_EQ(b.max.x() - b.min.x() + 1, 11 + 2 * 5 + 2);
    EXPECT_EQ(b.max.y() - b.min.y() + 1, 11 + 2 * 5 + 2);
    EXPECT_EQ(b.min.z(), 15 - 5 - 1);
    EXPECT_EQ(b.max.z(), 25 + 5 + 1);
    EXPECT_NEAR(esdf.distance(Cell(100, 100, 20)), 0.6, 1e-6);
    // A free cell inside the slack does not move the grid.
    m.set(Cell(110, 100, 20), Voxel::Free);
    esdf.update(m.commit());
    EXPECT_EQ(esdf.storedBox().min, b.min);
    EXPECT_EQ(esdf.storedBox().max, b.max);
}
