#pragma once
/// File > Import model: the converter (`capriccio render`) runs as a child process while the
/// window goes on drawing, so that its own OpenGL context, a crash or a long render of a large
/// model never touch the painting; its progress lines are shown, and Cancel ends it.
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <sys/types.h>
#include <thread>

namespace capriccio::app {

struct ModelImportRequest {
    std::filesystem::path model;  ///< OBJ, glTF, 3DS, DXF, COLLADA, FBX, ...
    std::filesystem::path output; ///< the .epix.exr to write
    int width = 1920, height = 1080;
    bool shadows = false;
};

/// The EPix the import of `model` writes: MODEL.epix.exr beside it, or MODEL-2.epix.exr (and on)
/// when that name is taken, so that an earlier render is never replaced.
std::filesystem::path import_output_for(const std::filesystem::path& model);

/// The `capriccio` executable beside `app` (the running capriccio-app), else the one on PATH.
std::filesystem::path converter_executable(const std::filesystem::path& app);

class ModelImport {
public:
    struct Outcome {
        bool ok = false;
        bool cancelled = false;
        std::filesystem::path output;
        std::string message; ///< the converter's last line: its summary, or its one-line error
    };

    ModelImport() = default;
    ~ModelImport(); ///< ends a running converter and waits for it
    ModelImport(const ModelImport&) = delete;
    ModelImport& operator=(const ModelImport&) = delete;

    /// Starts `converter render ...` on `request`. Throws Error when it cannot start.
    void start(const std::filesystem::path& converter, const ModelImportRequest& request);
    bool running() const noexcept { return m_reader.joinable(); }
    /// The converter's latest output line ("  1.20 s  shadow map" and the like).
    std::string progress() const;
    void cancel();
    /// Once the converter has ended: what came of it (then the import is not running).
    std::optional<Outcome> poll();
    /// Waits for the converter to end (tests and scripts).
    Outcome wait();

private:
    void read_output(int fd);

    mutable std::mutex m_mutex;
    std::string m_last_line;
    bool m_done = false;
    int m_status = 0;
    bool m_cancelled = false;
    pid_t m_pid = -1;
    std::filesystem::path m_output;
    std::thread m_reader;
};

} // namespace capriccio::app
