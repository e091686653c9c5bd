// The document file: save then open gives the same document (canvas, depth, material,
// checkpoints, undo and redo), the history replays to what was saved, and broken, hostile or
// truncated files are refused with one line while the files already there stay as they were.
#include "capriccio/core/error.h"
#include "capriccio/document/document_file.h"
#include "capriccio/document/document_journal.h"
#include "capriccio/model/cutout_art.h"
#include "cli_test_support.h"
#include "io/zip_archive.h"
#include "model_test_support.h"
#include "test_support.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <zlib.h>

using namespace capriccio;

namespace {

std::string read_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_bytes(const std::filesystem::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
}

void put(std::string& out, std::uint32_t v, int bytes) {
    for (int i = 0; i < bytes; ++i)
        out.push_back(char((v >> (8 * i)) & 0xff));
}

/// `from` written again as another zip tool would: every entry deflated (our writer only
/// stores), with local headers, a central directory and an end record.
void rezip_deflated(const std::filesystem::path& from, const std::filesystem::path& to) {
    const io::ZipReader zip(from);
    std::string out, directory;
    std::uint32_t count = 0;
    for (const std::string& name : zip.names()) {
        const std::vector<std::byte> b = zip.read(name, 1u << 30);
        const auto* data = reinterpret_cast<const Bytef*>(b.data());
        const auto crc = std::uint32_t(crc32(0, data, uInt(b.size())));
        std::string packed(compressBound(uLong(b.size())) + 64, '\0');
        z_stream z{};
        ASSERT_EQ(deflateInit2(&z, 6, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY), Z_OK);
        z.next_in = const_cast<Bytef*>(data);
        z.avail_in = uInt(b.size());
        z.next_out = reinterpret_cast<Bytef*>(packed.data());
        z.avail_out = uInt(packed.size());
        ASSERT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
        packed.resize(z.total_out);
        deflateEnd(&z);
        const auto offset = std::uint32_t(out.size());
        for (std::string* h : {&out, &directory}) {
            const bool central = h == &directory;
            put(*h, central ? 0x02014b50 : 0x04034b50, 4);
            if (central)
                put(*h, 20, 2); // made by
            put(*h, 20, 2);     // version needed
            put(*h, 0, 2);      // flags
            put(*h, 8, 2);      // deflated
            put(*h, 0, 4);      // time and date
            put(*h, crc, 4);
            put(*h, std::uint32_t(packed.size()), 4);
            put(*h, std::uint32_t(b.size()), 4);
            put(*h, std::uint32_t(name.size()), 2);
            put(*h, 0, 2); // extra
            if (central) {
                put(*h, 0, 2); // comment
                put(*h, 0, 2); // disk
                put(*h, 0, 2); // internal attributes
                put(*h, 0, 4); // external attributes
                put(*h, offset, 4);
            }
            *h += name;
        }
        out += packed;
        ++count;
    }
    const auto directory_at = std::uint32_t(out.size());
    out += directory;
    put(out, 0x06054b50, 4);
    put(out, 0, 4);
    put(out, count, 2);
    put(out, count, 2);
    put(out, std::uint32_t(directory.size()), 4);
    put(out, directory_at, 4);
    put(out, 0, 2);
    write_bytes(to, out);
}

Operation stroke(float y, Rgb c) {
    Operation op;
    op.kind = OperationKind::Stroke;
    op.colour.flat = {c.r, c.g, c.b, 1};
    op.brush = {.radius = 5, .hardness = 0.5f};
    op.samples = {{.x = 20, .y = y}, {.x = 140, .y = y + 10, .pressure = 0.6f}};
    op.seed = 11;
    return op;
}

Operation checkpoint(const std::string& name) {
    Operation op;
    op.kind = OperationKind::Checkpoint;
    op.name = name;
    return op;
}

/// Painting, a checkpoint, a cut-out, a z-buffer stroke, and two undone steps to redo.
std::unique_ptr<Document> painted() {
    auto d = test::sample_document("courtyard", 160, 100);
    d->apply(stroke(30, {1, 0, 0}));
    d->apply(checkpoint("red"));
    d->apply(test::place(model::make_cutout_art("person", 48), 80.5f, 75.5f));
    Operation ruin;
    ruin.kind = OperationKind::DepthStroke;
    ruin.depth_stroke = {.mode = model::DepthBrushMode::Background, .radius = 4};
    ruin.samples = {{.x = 120, .y = 20}, {.x = 130, .y = 25}};
    d->apply(ruin);
    d->apply(stroke(60, {0, 0, 1}));
    d->apply(stroke(70, {0, 1, 0}));
    d->undo();
    d->undo();
    return d;
}

void expect_same(const Document& a, const Document& b) {
    EXPECT_TRUE(a.canvas() == b.canvas());
    EXPECT_TRUE(a.depth() == b.depth());
    EXPECT_TRUE(a.material() == b.material());
    EXPECT_TRUE(a.materials() == b.materials());
    EXPECT_TRUE(a.accumulation() == b.accumulation());
    EXPECT_EQ(a.operations(), b.operations());
    EXPECT_EQ(a.undone_operations(), b.undone_operations());
    EXPECT_EQ(a.checkpoint_names(), b.checkpoint_names());
    for (const std::string& n : a.checkpoint_names())
        EXPECT_TRUE(*a.checkpoint(n) == *b.checkpoint(n)) << n;
}

} // namespace

TEST(DocumentFile, SaveThenOpenIsTheSameDocumentWithItsUndoAndRedo) {
    const auto dir = test::scratch_dir("document-file");
    auto live = painted();
    const auto file = dir / "court.capriccio";
    const std::string generation = save_document(*live, file);
    EXPECT_TRUE(is_document_file(file));
    DocumentFileInfo info;
    auto back = open_document(file, {.verify = true}, &info);
    EXPECT_EQ(info.generation, generation);
    expect_same(*back, *live);
    // Undo and redo go on from the file as they would have in the live document.
    while (live->can_redo()) {
        ASSERT_TRUE(back->redo());
        live->redo();
        expect_same(*back, *live);
    }
    // The history as saved replays to the live document.
    const Document replayed = back->replayed();
    EXPECT_TRUE(replayed.canvas() == live->canvas());
    EXPECT_TRUE(replayed.depth() == live->depth());
    for (int i = 0; i < 6; ++i) {
        ASSERT_TRUE(back->undo());
        live->undo();
        EXPECT_TRUE(back->canvas() == live->canvas());
        EXPECT_TRUE(back->depth() == live->depth());
    }
    EXPECT_FALSE(back->can_undo());
    EXPECT_TRUE(back->canvas() == back->input().colour);
}

TEST(DocumentFile, ADocumentZippedAgainWithDeflateOpensTheSame) {
    // Capriccio stores its pictures and reads them where they lie in the archive; a document
    // unpacked and zipped again by another tool has them deflated, and opens all the same.
    const auto dir = test::scratch_dir("document-file-deflated");
    auto live = painted();
    const auto file = dir / "court.capriccio";
    save_document(*live, file);
    const auto deflated = dir / "court-rezipped.capriccio";
    rezip_deflated(file, deflated);
    ASSERT_LT(std::filesystem::file_size(deflated), std::filesystem::file_size(file));
    EXPECT_TRUE(is_document_file(deflated));
    expect_same(*open_document(deflated, {.verify = true}), *live);
}

TEST(DocumentFile, ASnapshotSharesWhatNeverChangesAndCopiesWhatPaintingChanges) {
    // Painted only: the input and the checkpoint are the document's own, and the model is the
    // input's; only the canvas is copied.
    auto d = test::sample_document("courtyard", 160, 100);
    d->apply(stroke(30, {1, 0, 0}));
    d->apply(checkpoint("red"));
    const DocumentSnapshot s = snapshot_document(*d);
    EXPECT_EQ(s.input.get(), &d->input());
    ASSERT_EQ(s.checkpoints.count("red"), 1u);
    EXPECT_EQ(s.checkpoints.at("red").get(), d->checkpoint("red"));
    EXPECT_FALSE(s.depth || s.material || s.normal);
    EXPECT_TRUE(s.canvas == d->canvas());
    EXPECT_NE(s.canvas.data(), d->canvas().data());
    // Painting after the snapshot changes the document, not the snapshot.
    const Plane<Rgba> at_snapshot = d->canvas();
    d->apply(stroke(30, {0, 0, 1}));
    EXPECT_TRUE(s.canvas == at_snapshot);
    EXPECT_FALSE(s.canvas == d->canvas());

    // Modelled: the snapshot's model is the live one, as Document::model_epix gives it.
    const auto modelled = painted();
    const DocumentSnapshot m = snapshot_document(*modelled);
    ASSERT_TRUE(m.depth.has_value());
    const EPix current = current_epix(m), live = modelled->model_epix(true);
    EXPECT_TRUE(current.colour == live.colour);
    EXPECT_TRUE(current.depth == live.depth);
    EXPECT_TRUE(current.material == live.material);
    EXPECT_TRUE(current.materials == live.materials);
    EXPECT_EQ(current.normal.has_value(), live.normal.has_value());
    if (current.normal && live.normal) {
        EXPECT_TRUE(*current.normal == *live.normal);
    }
    EXPECT_EQ(current.material_coverage.has_value(), live.material_coverage.has_value());
}

TEST(DocumentFile, ASaveReplacesTheFileWholeAndAFailedOneLeavesItAlone) {
    const auto dir = test::scratch_dir("document-file-replace");
    auto d = painted();
    const auto file = dir / "court.capriccio";
    save_document(*d, file);
    const std::string first = read_bytes(file);
    d->redo();
    save_document(*d, file);
    EXPECT_NE(read_bytes(file), first);
    EXPECT_EQ(open_document(file)->operations(), d->operations());
    // A save into a folder that does not exist fails with one line and leaves no file.
    EXPECT_THROW(save_document(*d, dir / "absent" / "x.capriccio"), FileError);
    // A cut-out that cannot be written (an empty picture) fails before the file is touched.
    const std::string before = read_bytes(file);
    DocumentSnapshot bad = snapshot_document(*d);
    bad.checkpoints.emplace("broken", std::make_shared<const Plane<Rgba>>());
    EXPECT_THROW(save_document(bad, file), FileError);
    EXPECT_EQ(read_bytes(file), before);
    std::size_t entries = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        (void)e;
        ++entries;
    }
    EXPECT_EQ(entries, 1u) << "no temporary left beside the document";
}

TEST(DocumentFile, BrokenHostileAndTruncatedFilesGiveOneLine) {
    const auto dir = test::scratch_dir("document-file-broken");
    const auto good = dir / "good.capriccio";
    save_document(*painted(), good);
    const std::string bytes = read_bytes(good);
    auto patched = [&](const std::string& from, const std::string& to) {
        std::string t = bytes;
        const std::size_t at = t.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos && from.size() == to.size())
            t.replace(at, from.size(), to);
        return t;
    };
    const std::pair<std::string, std::string> cases[] = {
        {"", "too short"},
        {"not a zip at all, just some text that is long enough to look", "not a zip archive"},
        {bytes.substr(0, bytes.size() / 2), "truncated"},
        {bytes.substr(0, bytes.size() - 10), "truncated"},
        {patched("application/x-capriccio-document", "application/x-capriccio-documenu"),
         "CRC mismatch"},
        {patched("\"capriccio_document\": 1", "\"capriccio_document\": 9"), "CRC mismatch"},
        // A byte of the input picture, read in place: its CRC is checked all the same.
        {patched("capriccio sample courtyard", "capriccio sample courtyare"), "CRC mismatch"},
    };
    for (const auto& [content, expected] : cases) {
        const auto f = dir / "bad.capriccio";
        write_bytes(f, content);
        std::string m;
        try {
            open_document(f);
        } catch (const FileError& e) {
            m = e.what();
        }
        EXPECT_NE(m.find(expected), std::string::npos) << "got: " << m;
        EXPECT_NE(m.find("bad.capriccio"), std::string::npos) << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
    // Well-formed archives with a hostile document.json.
    const std::string json = [&] {
        const io::ZipReader zip(good);
        return zip.read_text("document.json", 1 << 26);
    }();
    auto with_json = [&](const std::string& from, const std::string& to) {
        std::string t = json;
        const std::size_t at = t.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos)
            t.replace(at, from.size(), to);
        const io::ZipReader zip(good);
        static int made = 0;
        const auto f = dir / ("hostile" + std::to_string(made++) + ".capriccio");
        io::ZipWriter out(f);
        for (const std::string& name : zip.names()) {
            const std::vector<std::byte> b = zip.read(name, 1u << 30);
            if (name == "document.json")
                out.add(name, t);
            else
                out.add(name, b);
        }
        out.finish();
        return f;
    };
    const std::pair<std::filesystem::path, std::string> hostile[] = {
        {with_json("\"capriccio_document\": 1", "\"capriccio_document\": 9"), "newer than"},
        {with_json("\"op\": \"stroke\"", "\"op\": \"smudge\""), "history[0].op"},
        {with_json("\"applied\": 4", "\"applied\": 99"), "applied"},
        {with_json("\"picture\": \"cutouts/", "\"picture\": \"../"), "history[2].cutout"},
        {with_json("\"size\": [", "\"size\": [7, "), "size"},
        {with_json("\"history\"", "\"histories\""), "history"},
        {with_json("{", "["), "not valid JSON"},
        {with_json("\"applied\": 4", "\"applied\": 1e999"), "not valid JSON"}, // beyond a double
    };
    for (const auto& [f, expected] : hostile) {
        std::string m;
        try {
            open_document(f);
        } catch (const FileError& e) {
            m = e.what();
        }
        EXPECT_NE(m.find(expected), std::string::npos) << "got: " << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    }
    EXPECT_THROW(open_document(dir / "absent.capriccio"), FileError);
    EXPECT_TRUE(is_document_file(good));
    write_bytes(dir / "half.capriccio", bytes.substr(0, bytes.size() / 2));
    EXPECT_FALSE(is_document_file(dir / "half.capriccio"));
    EXPECT_EQ(read_bytes(good), bytes) << "reading never writes";
}

// The verbs: a document is started, a recipe goes onto its history twice, a step is undone in
// the file, it is exported, and a crashed session's journal is recovered.
TEST(DocumentFile, TheCommandLineStartsUndoesExportsAndRecoversDocuments) {
    using test::quoted;
    using test::run_cli;
    const auto dir = test::scratch_dir("document-cli");
    const std::string in = quoted((dir / "in.epix.exr").string());
    const std::string doc = quoted((dir / "d.capriccio").string());
    const std::string recipe = quoted((dir / "r.json").string());
    ASSERT_EQ(run_cli("sample boxes --size 96,64 -o " + in).exit_code, 0);
    auto r = run_cli("document new " + in + " -o " + doc);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    r = run_cli("fill " + in + " -o " + quoted((dir / "x.png").string()) +
                " --colour 0,1,0 --lock material --at 48,62 --record " + recipe);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    for (int i = 0; i < 2; ++i) {
        r = run_cli("apply " + doc + " " + recipe + " -o " + doc);
        ASSERT_EQ(r.exit_code, 0) << r.out;
    }
    r = run_cli("document info " + doc);
    EXPECT_NE(r.out.find("2 operations applied, 0 to redo"), std::string::npos) << r.out;
    r = run_cli("document undo " + doc);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    r = run_cli("document info " + doc);
    EXPECT_NE(r.out.find("1 operations applied, 1 to redo"), std::string::npos) << r.out;
    r = run_cli("document export " + doc + " -o " + quoted((dir / "e.png").string()) +
                " --bits 16 --dpi 150");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_TRUE(std::filesystem::exists(dir / "e.png"));
    r = run_cli("recover " + doc);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.out.find("nothing to recover"), std::string::npos) << r.out;
    // A session that ends without a save leaves its journal; recover takes it in.
    r = run_cli("document session " + doc + " --steps 5");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    ASSERT_TRUE(std::filesystem::exists(journal_path(dir / "d.capriccio")));
    const auto expected = recover_journal(journal_path(dir / "d.capriccio"));
    r = run_cli("recover " + doc);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("recovered 5 change(s)"), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(journal_path(dir / "d.capriccio")));
    EXPECT_TRUE(open_document(dir / "d.capriccio")->canvas() == expected.document->canvas());
}

// The app journals a picture opened and painted but never saved ("in.epix.exr.journal"): the
// CLI recovers it into a document beside the picture, never over the picture.
TEST(DocumentFile, RecoveringAPicturesJournalWritesADocumentBesideIt) {
    using test::quoted;
    using test::run_cli;
    const auto dir = test::scratch_dir("document-cli-picture");
    const auto picture = dir / "in.epix.exr";
    ASSERT_EQ(run_cli("sample boxes --size 96,64 -o " + quoted(picture.string())).exit_code, 0);
    const std::string before = read_bytes(picture);
    Operation fill;
    fill.kind = OperationKind::Fill;
    fill.colour.flat = {0.2f, 0.4f, 0.9f, 1};
    {
        DocumentJournal journal(journal_path(picture), {.input = picture});
        journal.append_apply(fill);
    }
    const auto expected = recover_journal(journal_path(picture));
    auto r = run_cli("recover " + quoted(picture.string()) + " -o " + quoted(picture.string()));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.out.find("is the picture"), std::string::npos) << r.out;
    r = run_cli("recover " + quoted(picture.string()));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("into " + (dir / "in.capriccio").string()), std::string::npos) << r.out;
    EXPECT_EQ(read_bytes(picture), before) << "the picture is never written";
    EXPECT_FALSE(std::filesystem::exists(journal_path(picture)));
    const auto doc = open_document(dir / "in.capriccio");
    EXPECT_TRUE(doc->canvas() == expected.document->canvas());
    EXPECT_EQ(doc->operations().size(), 1u);
}
