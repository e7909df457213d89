/* ompl_scope: private helpers of the scene loaders (file slurping, tokens with line numbers). */
#pragma once

#include "ompl_scope/util/Error.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

namespace ompl_scope
{
    namespace detail
    {
        /** \brief Whole file as bytes; InputError when it cannot be opened. */
        inline std::string readWholeFile(const std::string &path)
        {
            std::ifstream in(path, std::ios::binary);
            if (!in)
                throw InputError(path, "", "cannot open file (missing or unreadable)");
            return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        }

        /** \brief Whitespace tokenizer over a text buffer that knows the line of each token. */
        class TextScanner
        {
        public:
            /** \brief Scans text[begin, end). */
            TextScanner(const std::string &text, std::size_t begin = 0, std::size_t end = std::string::npos)
              : s_(text), pos_(begin), end_(std::min(end, text.size()))
            {
            }
            /** \brief Next token on any line; false at end of input. Sets line(). */
            bool next(std::string &tok)
            {
                while (pos_ < end_ && isSpace(s_[pos_]))
                    line_ += s_[pos_++] == '\n';
                if (pos_ >= end_)
                    return false;
                tokLine_ = line_;
                const std::size_t b = pos_;
                while (pos_ < end_ && !isSpace(s_[pos_]))
                    ++pos_;
                tok.assign(s_, b, pos_ - b);
                return true;
            }
            /** \brief Skips the rest of the current line (including its newline). */
            void skipLine()
            {
                while (pos_ < end_ && s_[pos_] != '\n')
                    ++pos_;
                if (pos_ < end_)
                {
                    ++pos_;
                    ++line_;
                }
            }
            /** \brief "line N" (1-based) of the last token, for error messages. */
            std::string where() const { return "line " + std::to_string(tokLine_); }
            /** \brief 1-based line of the last token. */
            int line() const { return tokLine_; }

        private:
            static bool isSpace(char c)
            {
                return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
            }
            const std::string &s_;
            std::size_t pos_;
            std::size_t end_;
            int line_{1};
            int tokLine_{1};
        };

        /** \brief Parses a whole token as a finite number; false on garbage, NaN or inf
            (overflow gives inf; underflow to 0 is accepted). */
        inline bool parseFinite(const std::string &tok, double &out)
        {
            if (tok.empty())
                return false;
            char *endp = nullptr;
            out = std::strtod(tok.c_str(), &endp);
            return endp == tok.c_str() + tok.size() && std::isfinite(out);
        }
    }  // namespace detail
}  // namespace ompl_scope
