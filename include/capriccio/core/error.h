#pragma once
/// The one small exception hierarchy of Capriccio. Thrown at the boundaries (files, parsing, user
/// parameters); the CLI and the app catch `Error` at the top and show `what()` as one line.
#include <stdexcept>
#include <string>

namespace capriccio {

/// Base of every error Capriccio reports to a user. `what()` is one line with its context.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A file could not be opened, read or written (missing, permissions, full disk).
class FileError : public Error {
public:
    FileError(const std::string& path, const std::string& message)
        : Error(path + ": " + message), m_path(path) {}
    const std::string& path() const noexcept { return m_path; }

private:
    std::string m_path;
};

/// A file or text was read but its content is malformed, contradictory or unsupported.
class FormatError : public FileError {
public:
    using FileError::FileError;
};

/// A request exceeds a documented resource limit (image size, memory budget).
class LimitError : public Error {
public:
    using Error::Error;
};

/// A parameter given by the user (command line, recipe, UI) is out of range or malformed.
class ParameterError : public Error {
public:
    using Error::Error;
};

} // namespace capriccio
