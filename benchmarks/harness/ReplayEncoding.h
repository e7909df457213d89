/* ompl_scope harness: the byte-level encoding of a replay (varints, delta-coded index sets, zlib,
   base64) and the escaping that keeps a run's strings data inside an HTML page. */
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ompl_scope
{
    namespace harness
    {
        /** \brief Little-endian base-128 varints (LEB128) appended to a byte string. */
        class ByteWriter
        {
        public:
            /** \brief Appends v as an unsigned varint. */
            void u(std::uint64_t v);
            /** \brief Appends v zigzag-coded as a varint (small magnitudes stay short). */
            void s(std::int64_t v);
            /** \brief Appends an index set: its size, then the sorted indices as gaps (first from 0). */
            void indexSet(std::vector<std::uint32_t> sorted);
            /** \brief The bytes so far. */
            const std::string &bytes() const { return buf_; }

        private:
            std::string buf_;
        };

        /** \brief Reads what ByteWriter wrote (used by the tests; the page has its own reader). */
        class ByteReader
        {
        public:
            /** \brief Reader over a copy of bytes. */
            explicit ByteReader(std::string bytes) : b_(std::move(bytes)) {}
            /** \brief Next unsigned varint; throws std::runtime_error past the end. */
            std::uint64_t u();
            /** \brief Next zigzag varint. */
            std::int64_t s();
            /** \brief Next index set. */
            std::vector<std::uint32_t> indexSet();
            /** \brief True when every byte was read. */
            bool atEnd() const { return pos_ == b_.size(); }

        private:
            std::string b_;
            std::size_t pos_{0};
        };

        /** \brief zlib stream (RFC 1950) of bytes, what DecompressionStream("deflate") reads. */
        std::string zlibCompress(const std::string &bytes, int level = 6);
        /** \brief Inverse of zlibCompress; throws std::runtime_error on a corrupt stream. */
        std::string zlibDecompress(const std::string &z);
        /** \brief Standard base64 with padding. */
        std::string base64(const std::string &bytes);

        /** \brief JSON string literal of s that stays data inside an HTML script element: besides
            JSON's own escapes, '<', '>', '&', U+2028 and U+2029 become \\u escapes, so no
            "</script>" or "<!--" can appear, and invalid UTF-8 bytes become U+FFFD. */
        std::string scriptJsonString(const std::string &s);
        /** \brief s with &, <, >, " and ' as character references (HTML text and attributes). */
        std::string htmlEscape(const std::string &s);
    }  // namespace harness
}  // namespace ompl_scope
