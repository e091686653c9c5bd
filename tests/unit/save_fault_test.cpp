// Saves that fail: a full disk (RLIMIT_FSIZE with SIGXFSZ ignored, so that writes fail with
// EFBIG as they would with ENOSPC), a folder that is a file, a file name taken by a folder, and
// kill -9 at random moments of a save. Each must leave the old file byte for byte, no temporary
// beside it, the document as it was, and (for a failure that returns) one clear FileError.
#include "capriccio/core/error.h"
#include "capriccio/document/palette.h"
#include "capriccio/document/recipe.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/io/image_export.h"
#include "capriccio/io/load.h"
#include "capriccio/samples/sample_scenes.h"
#include "cli_test_support.h"
#include "test_support.h"

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <optional>
#include <random>
#include <string_view>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

using namespace capriccio;
namespace fs = std::filesystem;

namespace {

std::string bytes_of(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Files in `dir` other than `keep` (temporaries a save left behind).
std::vector<fs::path> others_in(const fs::path& dir, const std::vector<fs::path>& keep) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir))
        if (std::find(keep.begin(), keep.end(), e.path()) == keep.end())
            out.push_back(e.path());
    return out;
}

/// While alive, files of this process cannot grow beyond `bytes`: a write past it fails with
/// EFBIG (SIGXFSZ is ignored), as a write to a full disk fails with ENOSPC.
class FullDisk {
public:
    explicit FullDisk(rlim_t bytes) {
        getrlimit(RLIMIT_FSIZE, &m_saved);
        m_handler = std::signal(SIGXFSZ, SIG_IGN);
        rlimit limit = m_saved;
        limit.rlim_cur = bytes;
        setrlimit(RLIMIT_FSIZE, &limit);
    }
    ~FullDisk() {
        setrlimit(RLIMIT_FSIZE, &m_saved);
        std::signal(SIGXFSZ, m_handler);
    }
    FullDisk(const FullDisk&) = delete;
    FullDisk& operator=(const FullDisk&) = delete;

private:
    rlimit m_saved{};
    void (*m_handler)(int) = SIG_DFL;
};

/// `save()` throws a FileError naming `path`; afterwards `path` holds `old_bytes` and the folder
/// nothing else.
void expect_failed_save_keeps_old(const std::function<void()>& save, const fs::path& path,
                                  const std::string& old_bytes, const std::string& reason) {
    try {
        save();
        ADD_FAILURE() << "the save to " << path << " succeeded";
    } catch (const FileError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(path.string()), std::string::npos) << what;
        EXPECT_NE(what.find(reason), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
    EXPECT_EQ(bytes_of(path), old_bytes) << path << " changed";
    EXPECT_TRUE(others_in(path.parent_path(), {path}).empty()) << "a temporary was left";
}

Palette big_palette(const std::string& name, int presets) {
    Palette p{.name = name};
    for (int i = 0; i < presets; ++i)
        p.presets.push_back({.name = "preset " + std::to_string(i),
                             .help = "a preset long enough to make the file large",
                             .colour = {0.01f * float(i), 0.5f, 0.25f}});
    return p;
}

Recipe small_recipe(int strokes) {
    Recipe r{.width = 64, .height = 40};
    for (int i = 0; i < strokes; ++i) {
        RecipeStep s;
        s.op.samples = {{.x = float(i % 64), .y = 3}, {.x = 20, .y = float(i % 40)}};
        s.sample_world = {glm::dvec3(1, 2, 3), std::nullopt};
        r.steps.push_back(s);
    }
    return r;
}

/// Runs this test binary again with `env` added, running only `filter`; returns its pid.
pid_t spawn_self(const std::string& filter, const std::vector<std::string>& env) {
    std::vector<std::string> args = {"/proc/self/exe", "--gtest_filter=" + filter};
    std::vector<char*> argv;
    for (auto& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> envs(env);
    for (char** e = environ; *e; ++e) {
        // A sharded run (the sanitizer pass) would leave the child's one test to another shard.
        const std::string_view v(*e);
        if (!v.starts_with("GTEST_TOTAL_SHARDS=") && !v.starts_with("GTEST_SHARD_INDEX="))
            envs.emplace_back(*e);
    }
    std::vector<char*> envp;
    for (auto& e : envs)
        envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    return rc == 0 ? pid : -1;
}

// The two versions a killed saver alternates between, made the same way by both processes.
EPix version_a() {
    return render_sample_scene("city", {.width = 640, .height = 400, .seed = 1});
}
EPix version_b() {
    return render_sample_scene("city", {.width = 640, .height = 400, .seed = 2});
}

/// The same picture, depth and materials (the EXR bytes may differ between two writes of it:
/// OpenEXR compresses blocks on several threads).
bool same_epix(const EPix& a, const EPix& b) {
    return test::same_bytes(a.colour, b.colour) && test::same_bytes(a.depth, b.depth) &&
           test::same_bytes(a.material, b.material);
}

} // namespace

TEST(SaveFault, FullDiskKeepsTheOldEpixAndTheDocument) {
    const fs::path dir = test::scratch_dir("fault-full-epix");
    const fs::path path = dir / "scene.epix.exr";
    const EPix old_scene = render_sample_scene("boxes", {.width = 64, .height = 40});
    save_epix(old_scene, path);
    const std::string old_bytes = bytes_of(path);
    const EPix scene = render_sample_scene("city", {.width = 320, .height = 200});
    const EPix copy = scene;
    {
        const FullDisk disk(16 * 1024);
        expect_failed_save_keeps_old([&] { save_epix(scene, path); }, path, old_bytes, "disk full");
    }
    EXPECT_TRUE(scene.colour.pixels().size() == copy.colour.pixels().size() &&
                std::equal(scene.colour.pixels().begin(), scene.colour.pixels().end(),
                           copy.colour.pixels().begin(), [](const Rgba& a, const Rgba& b) {
                               return a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a;
                           }));
    EXPECT_NO_THROW(load(path)) << "the old file still loads";
    save_epix(scene, path); // and, with room again, the same save works
    EXPECT_EQ(load(path).epix.width(), 320);
}

TEST(SaveFault, FullDiskKeepsTheOldPictureAndTextFiles) {
    const fs::path dir = test::scratch_dir("fault-full-text");
    const EPix scene = render_sample_scene("city", {.width = 320, .height = 200});
    fs::create_directories(dir / "pictures"); // the folder of the picture holds it alone
    const fs::path picture = dir / "pictures" / "picture.png", palette = dir / "mine.palette.json",
                   recipe = dir / "steps.recipe.json";
    save_display_image(Plane<Rgba>(8, 8, Rgba{1, 0, 0, 1}), picture);
    save_palette(big_palette("old", 1), palette);
    save_recipe(small_recipe(1), recipe);
    const std::string old_picture = bytes_of(picture), old_palette = bytes_of(palette),
                      old_recipe = bytes_of(recipe);
    const Palette big = big_palette("new", 200);
    const Recipe steps = small_recipe(300);
    const FullDisk disk(8 * 1024);
    expect_failed_save_keeps_old([&] { save_display_image(scene.colour, picture); }, picture,
                                 old_picture, "cannot write");
    // Each save is checked on its own: the folder holds the three files.
    try {
        save_palette(big, palette);
        ADD_FAILURE() << "the palette save succeeded";
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("File too large"), std::string::npos) << e.what();
    }
    try {
        save_recipe(steps, recipe);
        ADD_FAILURE() << "the recipe save succeeded";
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("File too large"), std::string::npos) << e.what();
    }
    EXPECT_EQ(bytes_of(palette), old_palette);
    EXPECT_EQ(bytes_of(recipe), old_recipe);
    EXPECT_TRUE(others_in(dir, {dir / "pictures", palette, recipe}).empty())
        << "a temporary was left";
}

TEST(SaveFault, UnwritablePlacesFailWithOneClearLine) {
    // Tests may run as root, whom permissions do not stop: a folder that is a file and a file
    // name taken by a folder stop everyone.
    const fs::path dir = test::scratch_dir("fault-unwritable");
    const EPix scene = render_sample_scene("boxes", {.width = 64, .height = 40});
    std::ofstream(dir / "plain.txt") << "a file, not a folder\n";
    const fs::path inside_file = dir / "plain.txt" / "scene.epix.exr";
    EXPECT_THROW(save_epix(scene, inside_file), FileError);
    EXPECT_THROW(save_display_image(scene.colour, dir / "plain.txt" / "p.png"), FileError);
    EXPECT_THROW(save_palette(big_palette("p", 2), dir / "plain.txt" / "p.palette.json"),
                 FileError);
    EXPECT_THROW(save_recipe(small_recipe(2), dir / "plain.txt" / "r.recipe.json"), FileError);
    EXPECT_EQ(bytes_of(dir / "plain.txt"), "a file, not a folder\n");

    // The name is a folder (holding someone's work): the save fails and the folder stays.
    fs::create_directories(dir / "taken.epix.exr");
    std::ofstream(dir / "taken.epix.exr" / "work.txt") << "keep me\n";
    try {
        save_epix(scene, dir / "taken.epix.exr");
        ADD_FAILURE() << "saved over a folder";
    } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot replace the file"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(bytes_of(dir / "taken.epix.exr" / "work.txt"), "keep me\n");
    EXPECT_TRUE(others_in(dir, {dir / "plain.txt", dir / "taken.epix.exr"}).empty());

    // The CLI says it in one line and exits 1.
    save_epix(scene, dir / "in.epix.exr");
    const auto r = test::run_cli("fill " + test::quoted((dir / "in.epix.exr").string()) + " -o " +
                                 test::quoted(inside_file.string()) + " --colour 1,0,0");
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_NE(r.out.find(inside_file.string()), std::string::npos) << r.out;
}

TEST(SaveFault, CliOnAFullDiskKeepsTheOldResult) {
    const fs::path dir = test::scratch_dir("fault-full-cli");
    save_epix(render_sample_scene("city", {.width = 320, .height = 200}), dir / "in.epix.exr");
    const fs::path out = dir / "out.epix.exr";
    save_epix(render_sample_scene("boxes", {.width = 32, .height = 20}), out);
    const std::string old_bytes = bytes_of(out);
    // SIGXFSZ ignored is inherited through exec, so the CLI's writes fail like a full disk's.
    const std::string cmd = "trap '' XFSZ; ulimit -f 32; exec '" + std::string(CAPRICCIO_CLI) +
                            "' fill " + test::quoted((dir / "in.epix.exr").string()) + " -o " +
                            test::quoted(out.string()) + " --colour 1,0,0 2>&1";
    FILE* pipe = popen(cmd.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    std::string text;
    char buf[512];
    for (std::size_t n; (n = fread(buf, 1, sizeof buf, pipe)) > 0;)
        text.append(buf, n);
    const int status = pclose(pipe);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status << " " << text;
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
    EXPECT_NE(text.find("disk full"), std::string::npos) << text;
    EXPECT_EQ(bytes_of(out), old_bytes);
    EXPECT_TRUE(others_in(dir, {dir / "in.epix.exr", out}).empty()) << "a temporary was left";
}

// The saver that SaveFault.KillDuringSaveKeepsAWholeFile kills: saves two versions in turn,
// forever. Skipped when run as part of the suite.
TEST(SaveFaultChild, SavesUntilKilled) {
    const char* target = std::getenv("CAPRICCIO_SAVE_LOOP");
    if (!target)
        GTEST_SKIP() << "the saver of SaveFault.KillDuringSaveKeepsAWholeFile, run by it";
    const std::string spec = target;
    const bool text = spec.starts_with("palette:");
    const fs::path path = spec.substr(spec.find(':') + 1);
    const EPix a = text ? EPix{} : version_a(), b = text ? EPix{} : version_b();
    const Palette pa = big_palette("a", 2000), pb = big_palette("b", 3000);
    std::ofstream(path.string() + ".ready") << "ready\n";
    for (int i = 0;; ++i) {
        if (text)
            save_palette(i % 2 ? pb : pa, path);
        else
            save_epix(i % 2 ? b : a, path);
    }
}

namespace {

/// Kills savers of `kind` ("epix" or "palette") at `rounds` random moments; each time the file
/// must be one of the two versions whole (and load), temporaries being the only debris.
void kill_during_saves(const std::string& kind, int rounds) {
    const fs::path dir = test::scratch_dir("fault-kill-" + kind);
    const fs::path path = dir / (kind == "epix" ? "scene.epix.exr" : "mine.palette.json");
    const fs::path other = dir / (kind == "epix" ? "b.epix.exr" : "b.palette.json");
    auto save_version = [&](bool second, const fs::path& p) {
        if (kind == "epix")
            save_epix(second ? version_b() : version_a(), p);
        else
            save_palette(big_palette(second ? "b" : "a", second ? 3000 : 2000), p);
    };
    const fs::path ref = test::scratch_dir("fault-kill-ref-" + kind);
    const auto t0 = std::chrono::steady_clock::now();
    save_version(true, ref / other.filename());
    const double save_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    save_version(false, path);
    const std::string a = bytes_of(path), b = bytes_of(ref / other.filename());
    ASSERT_NE(a, b);
    std::optional<EPix> epix_a, epix_b;
    if (kind == "epix") {
        epix_a = load(path).epix;
        epix_b = load(ref / other.filename()).epix;
    }

    std::mt19937 random(20261214);
    std::uniform_real_distribution<double> moment(0.0, 3.0 * save_seconds);
    int mid_save = 0, was_b = 0, round = 0;
    for (; round < rounds; ++round) {
        const fs::path ready = path.string() + ".ready";
        fs::remove(ready);
        const pid_t pid = spawn_self("SaveFaultChild.SavesUntilKilled",
                                     {"CAPRICCIO_SAVE_LOOP=" + kind + ":" + path.string()});
        ASSERT_GT(pid, 0);
        for (int wait = 0; wait < 6000 && !fs::exists(ready); ++wait)
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        ASSERT_TRUE(fs::exists(ready)) << "the saver did not start";
        if (round % 2 == 0) {
            std::this_thread::sleep_for(std::chrono::duration<double>(moment(random)));
        } else {
            // Every other kill waits for a temporary to appear: a fast save's write is too short
            // for random moments to hit reliably (under a sanitizer, 60 of them all missed).
            const auto give_up = std::chrono::steady_clock::now() +
                                 std::chrono::duration<double>(3.0 * save_seconds + 1.0);
            while (others_in(dir, {path, ready}).empty() &&
                   std::chrono::steady_clock::now() < give_up) {
            }
        }
        kill(pid, SIGKILL);
        int status = 0;
        waitpid(pid, &status, 0);
        ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;

        const std::string now = bytes_of(path);
        if (kind == "epix") {
            EPix loaded;
            ASSERT_NO_THROW(loaded = load(path).epix) << "round " << round;
            const bool is_b = same_epix(loaded, *epix_b);
            ASSERT_TRUE(is_b || same_epix(loaded, *epix_a))
                << "round " << round << ": " << path << " is neither version";
            was_b += is_b ? 1 : 0;
        } else {
            ASSERT_TRUE(now == a || now == b) << "round " << round << ": " << path
                                              << " is neither version (" << now.size() << " bytes)";
            was_b += now == b ? 1 : 0;
            EXPECT_NO_THROW(read_palette(path));
        }
        // A kill mid-save leaves its temporary: debris beside the file, never the file.
        fs::remove(ready);
        const auto debris = others_in(dir, {path});
        mid_save += debris.empty() ? 0 : 1;
        for (const fs::path& d : debris) {
            EXPECT_NE(d.filename().string().find(".tmp-"), std::string::npos) << d;
            fs::remove(d);
        }
    }
    std::cout << kind << ": " << round << " kills, " << mid_save << " in the middle of a save, "
              << was_b << " found the second version\n";
    EXPECT_GT(mid_save, 0) << "no kill landed during a save; the test proved nothing";
}

} // namespace

TEST(SaveFault, KillDuringSaveKeepsAWholeFile) {
    kill_during_saves("epix", 15);
    kill_during_saves("palette", 15);
}
