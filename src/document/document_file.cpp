#include "capriccio/document/document_file.h"

#include "capriccio/core/error.h"
#include "capriccio/core/limits.h"
#include "capriccio/core/picture_digest.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/io/file_io.h"
#include "io/exr_reader.h"
#include "io/zip_archive.h"
#include "json_codec.h"
#include "model_epix.h"
#include "operation_json.h"

#include <atomic>
#include <cstring>
#include <random>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <unistd.h>

namespace capriccio {
namespace {

constexpr const char* kMimetype = "application/x-capriccio-document";
constexpr std::uint64_t kMaxJsonBytes = std::uint64_t(512) << 20;
constexpr std::uint64_t kMaxPlaneBytes = std::uint64_t(3) << 30;

/// A private scratch folder, removed with everything in it when done.
class ScratchFolder {
public:
    ScratchFolder() {
        static std::atomic<int> counter{0};
        m_path = std::filesystem::temp_directory_path() /
                 fmt::format("capriccio-document-{}-{}", ::getpid(), counter++);
        std::filesystem::remove_all(m_path);
        std::filesystem::create_directories(m_path / "checkpoints");
        std::filesystem::create_directories(m_path / "cutouts");
    }
    ~ScratchFolder() {
        std::error_code ec;
        std::filesystem::remove_all(m_path, ec);
    }
    ScratchFolder(const ScratchFolder&) = delete;
    ScratchFolder& operator=(const ScratchFolder&) = delete;
    std::filesystem::path operator/(const std::string& name) const { return m_path / name; }

private:
    std::filesystem::path m_path;
};

std::string new_generation() {
    std::random_device device;
    const std::uint64_t v = (std::uint64_t(device()) << 32) ^ device();
    return fmt::format("{:016x}", v);
}

/// Scene-linear premultiplied RGBA as a float OpenEXR (exact).
void write_rgba_exr(const Plane<Rgba>& plane, const std::filesystem::path& path) {
    auto out = OIIO::ImageOutput::create("exr");
    OIIO::ImageSpec spec(plane.width(), plane.height(), 4, OIIO::TypeDesc::FLOAT);
    spec.alpha_channel = 3;
    spec.attribute("compression", "zip");
    bool ok = out && out->open(path.string(), spec) &&
              out->write_image(OIIO::TypeDesc::FLOAT, plane.data());
    ok = out && out->close() && ok;
    if (!ok)
        throw FileError(path.string(), "cannot write: " + (out ? out->geterror() : "no writer"));
}

Plane<Rgba> read_rgba_exr(const std::filesystem::path& path, const std::string& name) {
    auto in = OIIO::ImageInput::open(path.string());
    if (!in)
        throw FormatError(name, "not a readable OpenEXR picture");
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.nchannels != 4 || spec.depth != 1)
        throw FormatError(name, "expected a picture of 4 channels (RGBA)");
    check_image_size(spec.width, spec.height, name);
    Plane<Rgba> plane(spec.width, spec.height);
    if (!in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, plane.data()))
        throw FormatError(name, "damaged picture: " + in->geterror());
    return plane;
}

/// Cut-out pictures are stored in the archive, one file per distinct picture.
struct EmbeddedCutouts {
    std::map<std::string, Plane<Rgba>> pictures; ///< entry name → picture
    operation_json::CutoutCodec writer() {
        return {.write = [this](const model::Cutout& c) -> nlohmann::json {
                    const std::string entry =
                        fmt::format("cutouts/{:016x}.exr", picture_digest(c.image));
                    pictures.emplace(entry, c.image);
                    return {{"picture", entry}, {"source", c.source}};
                },
                .read = {}};
    }
};

operation_json::CutoutCodec embedded_reader(const io::ZipReader& zip, const ScratchFolder& scratch,
                                            const std::string& file) {
    return {.write = {},
            .read = [&zip, &scratch, file](const json_codec::Reader& r, const nlohmann::json& j,
                                           const std::string& where) {
                const std::string entry = r.text(j, "picture", where, "");
                if (entry.rfind("cutouts/", 0) != 0 || entry.find("..") != std::string::npos)
                    r.fail(json_codec::path(where, "picture"),
                           "expected the name of a picture under cutouts/");
                if (!zip.contains(entry))
                    r.fail(json_codec::path(where, "picture"), "the archive has no " + entry);
                const std::filesystem::path tmp = scratch / "cutout.exr";
                zip.extract(entry, tmp, kMaxPlaneBytes);
                model::Cutout c;
                c.image = read_rgba_exr(tmp, file + ": " + entry);
                c.source = r.text(j, "source", where, "");
                return c;
            }};
}

} // namespace

namespace {

/// `current` when it differs from `input` (a byte compare reads; a copy would also write).
template <typename T>
std::optional<Plane<T>> if_changed(const Plane<T>& current, const Plane<T>& input) {
    const auto a = std::as_bytes(current.pixels()), b = std::as_bytes(input.pixels());
    if (a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size()) == 0)
        return std::nullopt;
    return current;
}

} // namespace

DocumentSnapshot snapshot_document(const Document& d, JournalMark journal) {
    const EPix& in = d.input();
    DocumentSnapshot s{.input = d.shared_input(),
                       .canvas = d.canvas(),
                       .depth = if_changed(d.depth(), in.depth),
                       .material = if_changed(d.material(), in.material),
                       .normal = std::nullopt,
                       .materials = d.materials(),
                       .geometry = d.geometry() != nullptr,
                       .operations = d.operations(),
                       .applied = 0,
                       .checkpoints = {},
                       .journal = std::move(journal)};
    if (d.normal() && in.normal)
        s.normal = if_changed(*d.normal(), *in.normal);
    s.applied = s.operations.size();
    for (Operation& op : d.undone_operations())
        s.operations.push_back(std::move(op));
    for (const std::string& name : d.checkpoint_names())
        s.checkpoints.emplace(name, d.shared_checkpoint(name));
    return s;
}

EPix current_epix(const DocumentSnapshot& s) {
    return document_detail::model_epix(*s.input, {.colour = &s.canvas,
                                                  .depth = s.depth ? &*s.depth : nullptr,
                                                  .material = s.material ? &*s.material : nullptr,
                                                  .normal = s.normal ? &*s.normal : nullptr,
                                                  .materials = &s.materials});
}

std::string save_document(const DocumentSnapshot& s, const std::filesystem::path& path) {
    const std::filesystem::path temporary = temporary_sibling(path);
    const std::string generation = new_generation();
    try {
        ScratchFolder scratch;
        save_epix(*s.input, scratch / "input.epix.exr");
        save_epix(current_epix(s), scratch / "current.epix.exr");
        EmbeddedCutouts cutouts;
        const operation_json::CutoutCodec codec = cutouts.writer();
        nlohmann::json history = nlohmann::json::array();
        for (const Operation& op : s.operations)
            history.push_back(operation_json::step_to_json(RecipeStep{.op = op}, codec));
        nlohmann::json checkpoints = nlohmann::json::array();
        int index = 0;
        for (const auto& [name, plane] : s.checkpoints) {
            const std::string entry = fmt::format("checkpoints/{}.exr", index++);
            write_rgba_exr(*plane, scratch / entry);
            checkpoints.push_back({{"name", name}, {"picture", entry}});
        }
        for (const auto& [entry, picture] : cutouts.pictures)
            write_rgba_exr(picture, scratch / entry);
        const nlohmann::json doc{{"capriccio_document", kDocumentFormatVersion},
                                 {"generation", generation},
                                 {"size", {s.input->width(), s.input->height()}},
                                 {"input", "input.epix.exr"},
                                 {"current", "current.epix.exr"},
                                 {"geometry", s.geometry},
                                 {"applied", s.applied},
                                 {"history", std::move(history)},
                                 {"checkpoints", std::move(checkpoints)},
                                 {"journal", {{"id", s.journal.id}, {"events", s.journal.events}}}};
        io::ZipWriter zip(temporary);
        zip.add("mimetype", std::string(kMimetype)); // first and stored, as OpenRaster does
        zip.add("document.json", doc.dump(1) + "\n");
        zip.add_file("input.epix.exr", scratch / "input.epix.exr");
        zip.add_file("current.epix.exr", scratch / "current.epix.exr");
        for (const auto& c : doc["checkpoints"])
            zip.add_file(c["picture"].get<std::string>(),
                         scratch / c["picture"].get<std::string>());
        for (const auto& [entry, picture] : cutouts.pictures)
            zip.add_file(entry, scratch / entry);
        zip.finish();
    } catch (const std::exception& e) {
        commit_temporary(temporary, path, false, "cannot save the document", e.what());
    }
    commit_temporary(temporary, path, true, "cannot save the document", "");
    return generation;
}

std::filesystem::path without_picture_extensions(std::filesystem::path path) {
    for (int i = 0; i < 2 && path.has_extension(); ++i) {
        const std::string ext = path.extension().string();
        if (ext != ".exr" && ext != ".epix" && ext != ".capriccio" && ext != ".png" &&
            ext != ".tif" && ext != ".tiff" && ext != ".jpg" && ext != ".jpeg")
            break;
        path.replace_extension();
    }
    return path;
}

bool is_document_file(const std::filesystem::path& path) {
    try {
        const io::ZipReader zip(path);
        return zip.first_name() == "mimetype" && zip.read_text("mimetype", 256) == kMimetype;
    } catch (const Error&) {
        return false;
    }
}

std::unique_ptr<Document> open_document(const std::filesystem::path& path,
                                        const OpenOptions& options, DocumentFileInfo* info) {
    const std::string file = path.string();
    const io::ZipReader zip(path);
    if (zip.first_name() != "mimetype" || zip.read_text("mimetype", 256) != kMimetype)
        throw FormatError(file, "not a Capriccio document (no Capriccio mimetype first)");
    if (!zip.contains("document.json"))
        throw FormatError(file, "not a Capriccio document (no document.json)");
    const json_codec::Reader r{file, nullptr};
    const nlohmann::json j = json_codec::parse_json(zip.read_text("document.json", kMaxJsonBytes),
                                                    file, "document.json");
    if (!j.is_object() || !j.contains("capriccio_document"))
        r.fail("document.json", "no \"capriccio_document\" version");
    const double version = r.number(j, "capriccio_document", "", 1, 1, 1e6);
    if (int(version) > kDocumentFormatVersion)
        r.fail("capriccio_document",
               fmt::format("version {} is newer than this Capriccio reads ({})", version,
                           kDocumentFormatVersion));
    for (const char* entry : {"input.epix.exr", "current.epix.exr"})
        if (!zip.contains(entry))
            throw FormatError(file, std::string("the archive has no ") + entry);
    ScratchFolder scratch;
    auto read_epix = [&](const char* entry) {
        // A stored entry (as Capriccio saves them) is read where it lies in the archive.
        const auto span = zip.stored_span(entry, kMaxPlaneBytes);
        if (!span)
            zip.extract(entry, scratch / entry, kMaxPlaneBytes);
        try {
            if (!span)
                return load_epix(scratch / entry);
            io::ExrReader exr(path, span->offset, span->size);
            return io::read_epix_file(exr).epix; // refuses a file without epix/version
        } catch (const Error& e) {
            const std::string m = e.what();
            const std::size_t colon = m.find(": ");
            throw FormatError(file, std::string(entry) + ": " +
                                        (colon == std::string::npos ? m : m.substr(colon + 2)));
        }
    };
    EPix input = read_epix("input.epix.exr");
    const nlohmann::json size = j.value("size", nlohmann::json());
    if (!size.is_array() || size.size() != 2 || size[0] != input.width() ||
        size[1] != input.height())
        r.fail("size", "does not match the input's size");
    auto doc = std::make_unique<Document>(std::move(input), options.settings);
    if (r.flag(j, "geometry", "", false))
        attach_geometry(*doc);
    const auto history = j.find("history");
    if (history == j.end() || !history->is_array())
        r.fail("history", "expected an array of operations");
    const double applied = r.number(j, "applied", "", 0, 0, double(history->size()));
    const operation_json::CutoutCodec codec = embedded_reader(zip, scratch, file);
    for (std::size_t i = 0; i < history->size(); ++i) {
        const std::string where = json_codec::path("history", i);
        const Operation op = operation_json::step_from_json(r, (*history)[i], where, codec).op;
        try {
            doc->apply(op);
        } catch (const FormatError&) {
            throw;
        } catch (const Error& e) {
            r.fail(where, e.what());
        }
    }
    for (std::size_t i = std::size_t(applied); i < history->size(); ++i)
        doc->undo();
    const auto checkpoints = j.find("checkpoints");
    if (checkpoints != j.end() && !checkpoints->is_array())
        r.fail("checkpoints", "expected an array");
    if (options.verify) {
        const EPix current = read_epix("current.epix.exr");
        if (!(current.colour == doc->canvas()) || !(current.depth == doc->depth()) ||
            !(current.material == doc->material()))
            r.fail("history", "does not replay to the saved canvas, depth and material");
        for (std::size_t i = 0; checkpoints != j.end() && i < checkpoints->size(); ++i) {
            const nlohmann::json& c = (*checkpoints)[i];
            const std::string where = json_codec::path("checkpoints", i);
            const std::string name = r.text(c, "name", where, "");
            const std::string entry = r.text(c, "picture", where, "");
            const Plane<Rgba>* replayed = doc->checkpoint(name);
            if (!replayed || !zip.contains(entry))
                r.fail(where, "checkpoint '" + name + "' is missing");
            zip.extract(entry, scratch / "checkpoint.exr", kMaxPlaneBytes);
            if (!(read_rgba_exr(scratch / "checkpoint.exr", file + ": " + entry) == *replayed))
                r.fail(where, "checkpoint '" + name + "' does not replay to the saved picture");
        }
    }
    if (info) {
        info->generation = r.text(j, "generation", "", "");
        const nlohmann::json& journal = r.object(j, "journal", "");
        info->journal.id = r.text(journal, "id", "journal", "");
        info->journal.events = std::uint64_t(r.number(journal, "events", "journal", 0, 0, 9.0e15));
    }
    return doc;
}

} // namespace capriccio
