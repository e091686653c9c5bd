#pragma once
// Runs the `capriccio` binary as a user would, capturing its output and exit status.
#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace capriccio::test {

struct CliResult {
    int exit_code = -1;
    std::string out; ///< stdout and stderr together
};

/// Runs `capriccio ARGS` through the shell; ARGS must already be quoted.
inline CliResult run_cli(const std::string& args) {
    CliResult r;
    const std::string cmd = std::string("'") + CAPRICCIO_CLI + "' " + args + " 2>&1";
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe)
        return r;
    std::array<char, 4096> buf{};
    std::size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0)
        r.out.append(buf.data(), n);
    const int status = pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
}

inline std::string quoted(const std::string& s) {
    return "'" + s + "'";
}

} // namespace capriccio::test
