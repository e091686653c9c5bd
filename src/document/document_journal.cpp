#include "capriccio/document/document_journal.h"

#include "capriccio/core/error.h"
#include "capriccio/core/limits.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/io/file_io.h"
#include "capriccio/io/load.h"
#include "json_codec.h"
#include "operation_json.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <zlib.h>

namespace capriccio {
namespace {

constexpr int kJournalVersion = 1;
constexpr std::uint64_t kMaxJournalBytes = std::uint64_t(4) << 30;

constexpr char kBase64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const unsigned char* p, std::size_t n) {
    std::string out;
    out.reserve((n + 2) / 3 * 4);
    for (std::size_t i = 0; i < n; i += 3) {
        const std::uint32_t v = std::uint32_t(p[i]) << 16 |
                                (i + 1 < n ? std::uint32_t(p[i + 1]) << 8 : 0) |
                                (i + 2 < n ? std::uint32_t(p[i + 2]) : 0);
        out += kBase64[(v >> 18) & 63];
        out += kBase64[(v >> 12) & 63];
        out += i + 1 < n ? kBase64[(v >> 6) & 63] : '=';
        out += i + 2 < n ? kBase64[v & 63] : '=';
    }
    return out;
}

/// Decodes into `out` (which has the expected size); false when the text is not that.
bool unbase64(const std::string& s, unsigned char* out, std::size_t n) {
    if (s.size() != (n + 2) / 3 * 4)
        return false;
    auto value = [](char c) -> int {
        const char* at = std::strchr(kBase64, c);
        return c != 0 && at ? int(at - kBase64) : (c == '=' ? 0 : -1);
    };
    std::size_t o = 0;
    for (std::size_t i = 0; i < s.size(); i += 4) {
        std::uint32_t v = 0;
        for (int k = 0; k < 4; ++k) {
            const int d = value(s[i + std::size_t(k)]);
            if (d < 0)
                return false;
            v = v << 6 | std::uint32_t(d);
        }
        for (int k = 2; k >= 0 && o < n; --k)
            out[o++] = static_cast<unsigned char>((v >> (8 * k)) & 0xff);
    }
    return true;
}

std::string crc_hex(const std::string& s) {
    return fmt::format("{:08x}", std::uint32_t(::crc32(0, reinterpret_cast<const Bytef*>(s.data()),
                                                       uInt(s.size()))));
}

/// Journal events carry their cut-out pictures whole (the journal stands alone).
operation_json::CutoutCodec inline_cutouts() {
    return {.write = [](const model::Cutout& c) -> nlohmann::json {
                return {{"w", c.image.width()},
                        {"h", c.image.height()},
                        {"source", c.source},
                        {"pixels", base64(reinterpret_cast<const unsigned char*>(c.image.data()),
                                          c.image.pixels().size() * sizeof(Rgba))}};
            },
            .read =
                [](const json_codec::Reader& r, const nlohmann::json& j, const std::string& where) {
                    const double w = r.number(j, "w", where, 0, 1, double(kMaxImageSide));
                    const double h = r.number(j, "h", where, 0, 1, double(kMaxImageSide));
                    check_image_size(std::int64_t(w), std::int64_t(h), r.file);
                    model::Cutout c;
                    c.image = Plane<Rgba>(int(w), int(h));
                    if (!unbase64(r.text(j, "pixels", where, ""),
                                  reinterpret_cast<unsigned char*>(c.image.data()),
                                  c.image.pixels().size() * sizeof(Rgba)))
                        r.fail(json_codec::path(where, "pixels"), "damaged picture");
                    c.source = r.text(j, "source", where, "");
                    return c;
                }};
}

std::string new_id() {
    std::random_device device;
    return fmt::format("{:08x}{:08x}", device(), device());
}

void write_all(int fd, const std::string& text, const std::filesystem::path& path) {
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            throw FileError(path.string(),
                            std::string("cannot write the journal: ") + std::strerror(errno));
        done += std::size_t(n);
    }
}

} // namespace

std::filesystem::path journal_path(const std::filesystem::path& document) {
    return std::filesystem::path(document.string() + ".journal");
}

DocumentJournal::DocumentJournal(std::filesystem::path path, JournalBase base, bool sync)
    : m_path(std::move(path)), m_base(std::move(base)), m_sync(sync) {
    open_fresh({});
}

DocumentJournal::~DocumentJournal() {
    if (m_fd >= 0)
        ::close(m_fd);
}

void DocumentJournal::open_fresh(const std::vector<std::string>& events) {
    m_id = new_id();
    const nlohmann::json header{
        {"capriccio_journal", kJournalVersion}, {"id", m_id},
        {"document", m_base.document.string()}, {"generation", m_base.generation},
        {"input", m_base.input.string()},       {"geometry", m_base.geometry}};
    std::string text;
    const std::string h = header.dump();
    text += h + " " + crc_hex(h) + "\n";
    for (const std::string& e : events)
        text += e + " " + crc_hex(e) + "\n";
    // Written whole beside the old one and renamed over it: a crash leaves one or the other.
    const std::filesystem::path temporary = temporary_sibling(m_path);
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
        throw FileError(m_path.string(),
                        std::string("cannot create the journal: ") + std::strerror(errno));
    try {
        write_all(fd, text, m_path);
        if (::fdatasync(fd) != 0)
            throw FileError(m_path.string(), "cannot flush the journal");
    } catch (...) {
        ::close(fd);
        std::filesystem::remove(temporary);
        throw;
    }
    ::close(fd);
    commit_temporary(temporary, m_path, true, "cannot start the journal", "");
    if (m_fd >= 0)
        ::close(m_fd);
    m_fd = ::open(m_path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (m_fd < 0)
        throw FileError(m_path.string(),
                        std::string("cannot open the journal: ") + std::strerror(errno));
    m_lines = events;
    m_events = events.size();
}

void DocumentJournal::append_line(const std::string& json) {
    write_all(m_fd, json + " " + crc_hex(json) + "\n", m_path);
    if (m_sync && ::fdatasync(m_fd) != 0)
        throw FileError(m_path.string(), "cannot flush the journal");
    m_lines.push_back(json);
    ++m_events;
}

void DocumentJournal::append_apply(const Operation& op) {
    const nlohmann::json j{
        {"event", "apply"},
        {"step", operation_json::step_to_json(RecipeStep{.op = op}, inline_cutouts())}};
    append_line(j.dump());
}

void DocumentJournal::append_undo() {
    append_line(R"({"event":"undo"})");
}

void DocumentJournal::append_redo() {
    append_line(R"({"event":"redo"})");
}

void DocumentJournal::rebase(const std::filesystem::path& document, const std::string& generation,
                             const JournalMark& mark) {
    if (mark.id != m_id || mark.events > m_events)
        throw ParameterError("the save's journal mark is not of this journal");
    const std::vector<std::string> since(m_lines.begin() + std::ptrdiff_t(mark.events),
                                         m_lines.end());
    m_base = {.document = document, .generation = generation, .input = {}, .geometry = false};
    open_fresh(since);
}

void DocumentJournal::discard() {
    if (m_fd >= 0)
        ::close(m_fd);
    m_fd = -1;
    std::error_code ec;
    std::filesystem::remove(m_path, ec);
}

RecoveredDocument recover_journal(const std::filesystem::path& journal,
                                  const DocumentSettings& settings) {
    const std::string file = journal.string();
    const std::string text = read_text_file(journal, kMaxJournalBytes, "journal");
    const json_codec::Reader r{file, nullptr};
    // Lines "JSON CRC"; the last may be cut short by the crash.
    std::vector<nlohmann::json> lines;
    bool damaged = false;
    std::size_t at = 0;
    while (at < text.size() && !damaged) {
        const std::size_t end = text.find('\n', at);
        const std::string line = text.substr(at, end == std::string::npos ? end : end - at);
        const std::size_t space = line.rfind(' ');
        if (end == std::string::npos || space == std::string::npos ||
            crc_hex(line.substr(0, space)) != line.substr(space + 1)) {
            damaged = true;
            break;
        }
        nlohmann::json j = nlohmann::json::parse(line.substr(0, space), nullptr, false);
        if (j.is_discarded() || !j.is_object()) {
            damaged = true;
            break;
        }
        lines.push_back(std::move(j));
        at = end + 1;
    }
    if (lines.empty() || !lines[0].contains("capriccio_journal"))
        throw FormatError(file, "not a Capriccio journal (no header line)");
    const nlohmann::json& h = lines[0];
    if (r.number(h, "capriccio_journal", "", 1, 1, 1e6) > kJournalVersion)
        r.fail("capriccio_journal", "newer than this Capriccio reads");
    const std::string id = r.text(h, "id", "", "");
    const std::filesystem::path document(r.text(h, "document", "", ""));
    const std::filesystem::path input(r.text(h, "input", "", ""));
    RecoveredDocument out;
    std::uint64_t skip = 0;
    if (!document.empty()) {
        DocumentFileInfo info;
        out.document = open_document(document, {.settings = settings}, &info);
        if (info.generation == r.text(h, "generation", "", ""))
            skip = 0; // the journal began from this very file
        else if (info.journal.id == id)
            skip = info.journal.events; // a later save took in the journal's first events
        else
            throw FormatError(file, fmt::format("the journal does not belong to {} as it now is "
                                                "(saved since by another session?)",
                                                document.string()));
    } else if (!input.empty()) {
        out.document = std::make_unique<Document>(load_epix(input), settings);
        if (r.flag(h, "geometry", "", true))
            attach_geometry(*out.document);
    } else {
        r.fail("", "the journal names neither a document nor an input");
    }
    const operation_json::CutoutCodec cutouts = inline_cutouts();
    for (std::size_t i = 1 + std::size_t(skip); i < lines.size(); ++i) {
        const std::string where = fmt::format("event {}", i);
        const std::string event = r.text(lines[i], "event", where, "");
        if (event == "undo")
            out.document->undo();
        else if (event == "redo")
            out.document->redo();
        else if (event == "apply")
            out.document->apply(operation_json::step_from_json(r, r.object(lines[i], "step", where),
                                                               json_codec::path(where, "step"),
                                                               cutouts)
                                    .op);
        else
            r.fail(where, "unknown event \"" + event + "\"");
        ++out.events;
    }
    out.damaged_tail = damaged;
    return out;
}

} // namespace capriccio
