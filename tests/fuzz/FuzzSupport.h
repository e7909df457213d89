/* ompl_scope fuzzing: what every fuzz target shares (a temp file per input, the crash contract).
   A target is a plain function fuzzOne(data, size) that the replay test calls on every stored
   input and that, in the libFuzzer build only, OMPL_SCOPE_FUZZ_ENTRY wraps as LLVMFuzzerTestOneInput. */
#pragma once

#include "ompl_scope/util/Error.h"

#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

namespace ompl_scope
{
    namespace fuzz
    {
        /** \brief One input written to a per-process temp file (the loaders take paths); removed
            when destroyed. ext picks the loader's format (".bt", ".pcd", ...). */
        class TempInput
        {
        public:
            /** \brief Writes data[0, size) to $TMPDIR (or /tmp)/ompl_scope_fuzz_<pid><ext>. */
            TempInput(const std::uint8_t *data, std::size_t size, const std::string &ext)
              : path_(dir() + "/ompl_scope_fuzz_" + std::to_string(::getpid()) + ext)
            {
                std::ofstream out(path_, std::ios::binary | std::ios::trunc);
                out.write(reinterpret_cast<const char *>(data), (std::streamsize)size);
                out.close();
                if (!out)
                {
                    // Not the loader's fault: stop loudly rather than fuzz an empty file.
                    std::fprintf(stderr, "fuzz: cannot write %s\n", path_.c_str());
                    std::abort();
                }
            }
            TempInput(const TempInput &) = delete;
            TempInput &operator=(const TempInput &) = delete;
            ~TempInput() { std::remove(path_.c_str()); }
            /** \brief Path of the temp file. */
            const std::string &path() const { return path_; }

        private:
            static std::string dir()
            {
                const char *t = std::getenv("TMPDIR");
                return t != nullptr && *t != '\0' ? std::string(t) : std::string("/tmp");
            }
            std::string path_;
        };

        /** \brief Runs f on one input under the bad-input contract: an InputError is the right
            answer to a bad file and is swallowed; anything else propagates to the caller (the
            replay test fails, the libFuzzer wrapper aborts). */
        template <class F>
        int underContract(F &&f)
        {
            try
            {
                f();
            }
            catch (const InputError &)
            {
            }
            return 0;
        }
    }  // namespace fuzz
}  // namespace ompl_scope

#ifdef OMPL_SCOPE_LIBFUZZER
/** Thin libFuzzer entry point around NS::fuzzOne: an escaping exception is a crash, reported
    with its what() so the artifact explains itself. */
#define OMPL_SCOPE_FUZZ_ENTRY(NS)                                                          \
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)      \
    {                                                                                      \
        try                                                                                \
        {                                                                                  \
            return NS::fuzzOne(data, size);                                                \
        }                                                                                  \
        catch (const std::exception &e)                                                    \
        {                                                                                  \
            std::fprintf(stderr, "fuzz: exception other than InputError: %s\n", e.what()); \
        }                                                                                  \
        catch (...)                                                                        \
        {                                                                                  \
            std::fprintf(stderr, "fuzz: non-std exception\n");                             \
        }                                                                                  \
        std::abort();                                                                      \
    }
#else
#define OMPL_SCOPE_FUZZ_ENTRY(NS)
#endif
