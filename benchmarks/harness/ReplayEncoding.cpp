#include "harness/ReplayEncoding.h"

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace ompl_scope
{
    namespace harness
    {
        void ByteWriter::u(std::uint64_t v)
        {
            while (v >= 0x80)
            {
                buf_.push_back((char)((v & 0x7f) | 0x80));
                v >>= 7;
            }
            buf_.push_back((char)v);
        }

        void ByteWriter::s(std::int64_t v)
        {
            u(((std::uint64_t)v << 1) ^ (std::uint64_t)(v >> 63));
        }

        void ByteWriter::indexSet(std::vector<std::uint32_t> sorted)
        {
            std::sort(sorted.begin(), sorted.end());
            u(sorted.size());
            std::uint32_t prev = 0;
            for (std::uint32_t i : sorted)
            {
                u(i - prev);
                prev = i;
            }
        }

        std::uint64_t ByteReader::u()
        {
            std::uint64_t v = 0;
            for (int shift = 0; shift < 64; shift += 7)
            {
                if (pos_ >= b_.size())
                    throw std::runtime_error("replay bytes: varint past the end");
                const auto c = (unsigned char)b_[pos_++];
                v |= (std::uint64_t)(c & 0x7f) << shift;
                if (!(c & 0x80))
                    return v;
            }
            throw std::runtime_error("replay bytes: varint longer than 64 bits");
        }

        std::int64_t ByteReader::s()
        {
            const std::uint64_t z = u();
            return (std::int64_t)(z >> 1) ^ -(std::int64_t)(z & 1);
        }

        std::vector<std::uint32_t> ByteReader::indexSet()
        {
            const std::uint64_t n = u();
            std::vector<std::uint32_t> out;
            out.reserve((std::size_t)std::min<std::uint64_t>(n, b_.size()));
            std::uint32_t prev = 0;
            for (std::uint64_t k = 0; k < n; ++k)
                out.push_back(prev += (std::uint32_t)u());
            return out;
        }

        std::string zlibCompress(const std::string &bytes, int level)
        {
            uLongf n = compressBound(bytes.size());
            std::string out(n, '\0');
            if (compress2((Bytef *)out.data(), &n, (const Bytef *)bytes.data(), bytes.size(), level) != Z_OK)
                throw std::runtime_error("zlib compress2 failed");
            out.resize(n);
            return out;
        }

        std::string zlibDecompress(const std::string &z)
        {
            z_stream st{};
            if (inflateInit(&st) != Z_OK)
                throw std::runtime_error("zlib inflateInit failed");
            std::string out;
            char chunk[65536];
            st.next_in = (Bytef *)z.data();
            st.avail_in = (uInt)z.size();
            int rc = Z_OK;
            while (rc != Z_STREAM_END)
            {
                st.next_out = (Bytef *)chunk;
                st.avail_out = sizeof chunk;
                rc = inflate(&st, Z_NO_FLUSH);
                if (rc != Z_OK && rc != Z_STREAM_END)
                {
                    inflateEnd(&st);
                    throw std::runtime_error("zlib stream is corrupt or truncated");
                }
                out.append(chunk, sizeof chunk - st.avail_out);
                if (rc == Z_OK && st.avail_in == 0 && st.avail_out != 0)
                {
                    inflateEnd(&st);
                    throw std::runtime_error("zlib stream is truncated");
                }
            }
            inflateEnd(&st);
            return out;
        }

        std::string base64(const std::string &bytes)
        {
            static const char *k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
            std::string out;
            out.reserve((bytes.size() + 2) / 3 * 4);
            std::size_t i = 0;
            for (; i + 2 < bytes.size(); i += 3)
            {
                const std::uint32_t v =
                    ((unsigned char)bytes[i] << 16) | ((unsigned char)bytes[i + 1] << 8) | (unsigned char)bytes[i + 2];
                out += k[v >> 18];
                out += k[(v >> 12) & 63];
                out += k[(v >> 6) & 63];
                out += k[v & 63];
            }
            if (i < bytes.size())
            {
                const bool two = i + 1 < bytes.size();
                const std::uint32_t v = ((unsigned char)bytes[i] << 16) | (two ? (unsigned char)bytes[i + 1] << 8 : 0);
                out += k[v >> 18];
                out += k[(v >> 12) & 63];
                out += two ? k[(v >> 6) & 63] : '=';
                out += '=';
            }
            return out;
        }

        namespace
        {
            /** Length of the valid UTF-8 sequence at s[i] (0 when invalid). */
            std::size_t utf8Length(const std::string &s, std::size_t i)
            {
                const auto c = (unsigned char)s[i];
                const std::size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
                if (n == 0 || (n > 1 && c < 0xc2) || i + n > s.size())
                    return 0;
                for (std::size_t k = 1; k < n; ++k)
                    if (((unsigned char)s[i + k] >> 6) != 2)
                        return 0;
                return n;
            }
        }  // namespace

        std::string scriptJsonString(const std::string &s)
        {
            std::string o = "\"";
            char b[8];
            for (std::size_t i = 0; i < s.size();)
            {
                const auto c = (unsigned char)s[i];
                const std::size_t n = utf8Length(s, i);
                if (n == 0)
                {
                    o += "\\ufffd";
                    ++i;
                    continue;
                }
                if (n == 3 && c == 0xe2 && (unsigned char)s[i + 1] == 0x80 &&
                    ((unsigned char)s[i + 2] == 0xa8 || (unsigned char)s[i + 2] == 0xa9))
                    o += (unsigned char)s[i + 2] == 0xa8 ? "\\u2028" : "\\u2029";
                else if (c == '"' || c == '\\')
                    o += std::string("\\") + (char)c;
                else if (c < 0x20 || c == '<' || c == '>' || c == '&' || c == 0x7f)
                {
                    std::snprintf(b, sizeof b, "\\u%04x", c);
                    o += b;
                }
                else
                    o.append(s, i, n);
                i += n;
            }
            return o + "\"";
        }

        std::string htmlEscape(const std::string &s)
        {
            std::string o;
            for (char c : s)
                switch (c)
                {
                    case '&':
                        o += "&amp;";
                        break;
                    case '<':
                        o += "&lt;";
                        break;
                    case '>':
                        o += "&gt;";
                        break;
                    case '"':
                        o += "&quot;";
                        break;
                    case '\'':
                        o += "&#39;";
                        break;
                    default:
                        o += c;
                }
            return o;
        }
    }  // namespace harness
}  // namespace ompl_scope
