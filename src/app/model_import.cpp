#include "model_import.h"

#include "capriccio/core/error.h"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace capriccio::app {

std::filesystem::path import_output_for(const std::filesystem::path& model) {
    const std::filesystem::path stem = model.parent_path() / model.stem();
    std::filesystem::path out = stem.string() + ".epix.exr";
    for (int n = 2; std::filesystem::exists(out); ++n)
        out = stem.string() + "-" + std::to_string(n) + ".epix.exr";
    return out;
}

std::filesystem::path converter_executable(const std::filesystem::path& app) {
    const std::filesystem::path beside = app.parent_path() / "capriccio";
    if (::access(beside.c_str(), X_OK) == 0)
        return beside;
    return "capriccio"; // found on PATH by posix_spawnp
}

ModelImport::~ModelImport() {
    if (running()) {
        cancel();
        wait();
    }
}

void ModelImport::start(const std::filesystem::path& converter, const ModelImportRequest& r) {
    if (running())
        throw Error("import: a model is being imported already");
    const std::vector<std::string> args = {
        converter.string(),
        "render",
        r.model.string(),
        "-o",
        r.output.string(),
        "--size",
        std::to_string(r.width) + "x" + std::to_string(r.height),
    };
    std::vector<char*> argv;
    for (const std::string& a : args)
        argv.push_back(const_cast<char*>(a.c_str()));
    if (r.shadows)
        argv.push_back(const_cast<char*>("--shadows"));
    argv.push_back(nullptr);

    int pipe_fds[2];
    if (::pipe(pipe_fds) != 0)
        throw Error(std::string("import: cannot make a pipe: ") + std::strerror(errno));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
    pid_t pid = -1;
    const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(pipe_fds[1]);
    if (rc != 0) {
        ::close(pipe_fds[0]);
        throw Error("import: cannot start " + converter.string() + ": " + std::strerror(rc));
    }
    std::lock_guard lock(m_mutex);
    m_pid = pid;
    m_done = m_cancelled = false;
    m_status = 0;
    m_last_line = "starting the converter";
    m_output = r.output;
    m_reader = std::thread([this, fd = pipe_fds[0]] { read_output(fd); });
}

void ModelImport::read_output(int fd) {
    std::string pending;
    char buffer[4096];
    for (;;) {
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            break;
        pending.append(buffer, std::size_t(n));
        for (std::size_t end; (end = pending.find('\n')) != std::string::npos;) {
            std::string line = pending.substr(0, end);
            pending.erase(0, end + 1);
            const std::size_t first = line.find_first_not_of(' ');
            if (first == std::string::npos)
                continue;
            std::lock_guard lock(m_mutex);
            m_last_line = line.substr(first);
        }
    }
    ::close(fd);
    int status = 0;
    while (::waitpid(m_pid, &status, 0) < 0 && errno == EINTR) {
    }
    std::lock_guard lock(m_mutex);
    if (!pending.empty())
        m_last_line = pending;
    m_status = status;
    m_done = true;
}

std::string ModelImport::progress() const {
    std::lock_guard lock(m_mutex);
    return m_last_line;
}

void ModelImport::cancel() {
    std::lock_guard lock(m_mutex);
    if (m_pid > 0 && !m_done) {
        m_cancelled = true;
        ::kill(m_pid, SIGTERM);
    }
}

std::optional<ModelImport::Outcome> ModelImport::poll() {
    {
        std::lock_guard lock(m_mutex);
        if (!m_reader.joinable() || !m_done)
            return std::nullopt;
    }
    m_reader.join();
    Outcome o;
    o.cancelled = m_cancelled;
    o.output = m_output;
    o.message = m_last_line;
    o.ok = !m_cancelled && WIFEXITED(m_status) && WEXITSTATUS(m_status) == 0 &&
           std::filesystem::exists(m_output);
    if (!o.ok && !o.cancelled && WIFSIGNALED(m_status))
        o.message = "the converter ended on signal " + std::to_string(WTERMSIG(m_status));
    m_pid = -1;
    return o;
}

ModelImport::Outcome ModelImport::wait() {
    for (;;) {
        if (auto o = poll())
            return *o;
        if (!running())
            return {};
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
}

} // namespace capriccio::app
