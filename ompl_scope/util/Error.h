/* ompl_scope: the error types every entry point maps to an exit status. */
#pragma once

#include <stdexcept>
#include <string>

namespace ompl_scope
{
    /** \brief Bad user input (file, field, value). Executables exit with status 2 on it.
        what() is one line: "<file>: <field>: <what was expected>". */
    class InputError : public std::runtime_error
    {
    public:
        /** \brief Error about field in file; message says what was expected or found. */
        InputError(const std::string &file, const std::string &field, const std::string &message)
          : std::runtime_error(file + ": " + (field.empty() ? std::string() : field + ": ") + message)
          , file_(file)
          , field_(field)
        {
        }
        /** \brief The offending file (or "<api>" for programmatic input). */
        const std::string &file() const { return file_; }
        /** \brief The offending field, key or line ("line 12"); may be empty. */
        const std::string &field() const { return field_; }

    private:
        std::string file_;
        std::string field_;
    };
}  // namespace ompl_scope
