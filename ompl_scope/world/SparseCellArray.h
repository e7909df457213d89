/* ompl_scope: a per-cell value over a grid, stored only in the blocks holding non-default values. */
#pragma once

#include "ompl_scope/world/Grid.h"

#include <cstddef>
#include <memory>
#include <vector>

namespace ompl_scope
{
    /** \brief Value per cell of a grid (by GridGeometry::index) that reads as a default
        everywhere except where set otherwise; storage goes by blocks of 8 x 8 x 8 cells, allocated
        at the first non-default value and freed when every value in them is back to the default.
        Memory follows the cells holding a value (a surface of cells costs one block per 64 of
        them), not the grid. */
    template <typename T>
    class SparseCellArray
    {
    public:
        /** \brief All cells of a dims-sized grid at value def. */
        SparseCellArray(const Eigen::Vector3i &dims, T def) : dims_(dims), def_(def)
        {
            bdims_ = (dims.array() + (kSide - 1)) / kSide;
            blocks_.resize((std::size_t)bdims_.x() * bdims_.y() * bdims_.z());
        }
        /** \brief Every cell back to the default (frees all blocks). */
        void reset()
        {
            for (auto &b : blocks_)
                b.reset();
        }
        /** \brief Value at linear cell index i. */
        T get(std::size_t i) const
        {
            std::size_t b, k;
            locate(i, b, k);
            const Block *blk = blocks_[b].get();
            return blk ? blk->v[k] : def_;
        }
        /** \brief Sets the value at linear cell index i. */
        void set(std::size_t i, T v)
        {
            std::size_t b, k;
            locate(i, b, k);
            Block *blk = blocks_[b].get();
            if (!blk)
            {
                if (v == def_)
                    return;
                blocks_[b] = std::make_unique<Block>(def_);
                blk = blocks_[b].get();
            }
            const bool was = blk->v[k] != def_, is = v != def_;
            blk->v[k] = v;
            blk->used += (int)is - (int)was;
            if (blk->used == 0)
                blocks_[b].reset();
        }
        /** \brief Blocks allocated (for memory accounting). */
        std::size_t blocks() const
        {
            std::size_t n = 0;
            for (const auto &b : blocks_)
                n += b != nullptr;
            return n;
        }

    private:
        static constexpr int kSide = 8;
        struct Block
        {
            explicit Block(T def)
            {
                for (T &x : v)
                    x = def;
            }
            T v[kSide * kSide * kSide];
            int used{0};  // non-default values in v
        };
        void locate(std::size_t i, std::size_t &b, std::size_t &k) const
        {
            const std::size_t x = i % dims_.x(), yz = i / dims_.x();
            const std::size_t y = yz % dims_.y(), z = yz / dims_.y();
            b = (x / kSide) + bdims_.x() * ((y / kSide) + (std::size_t)bdims_.y() * (z / kSide));
            k = (x % kSide) + kSide * ((y % kSide) + kSide * (z % kSide));
        }

        Eigen::Vector3i dims_, bdims_;
        T def_;
        std::vector<std::unique_ptr<Block>> blocks_;
    };
}  // namespace ompl_scope
