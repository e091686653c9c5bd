// `capriccio document new|info|undo|export|session` and `capriccio recover`: documents
// (*.capriccio, docs/document-format.md) from the command line. Other verbs read and write
// documents too: `apply DOC.capriccio RECIPE -o DOC.capriccio` appends a recipe to a history.
#include "capriccio/core/error.h"
#include "capriccio/core/picture_digest.h"
#include "capriccio/document/document.h"
#include "capriccio/document/document_export.h"
#include "capriccio/document/document_file.h"
#include "capriccio/document/document_geometry.h"
#include "capriccio/document/document_journal.h"
#include "capriccio/io/load.h"
#include "commands.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <future>
#include <memory>
#include <random>

namespace capriccio::cli {
namespace {

/// A painting session for the crash test: strokes, undos and background saves, each change
/// journalled, reported on stdout as "next DIGEST" (applied, not yet journalled) and "done"
/// (journalled), with "saving" and "saved" around each save.
void run_session(const std::string& file, int steps, int save_every, std::uint32_t seed) {
    DocumentFileInfo info;
    std::unique_ptr<Document> doc = open_document(file, {}, &info);
    DocumentJournal journal(journal_path(file), {.document = file, .generation = info.generation});
    std::future<std::string> saving;
    JournalMark saving_mark;
    std::mt19937 random(seed);
    const int w = doc->canvas().width(), h = doc->canvas().height();
    auto finish_save = [&] {
        const std::string generation = saving.get();
        journal.rebase(file, generation, saving_mark);
        fmt::print("saved\n");
        std::fflush(stdout);
    };
    for (int i = 0; i < steps; ++i) {
        const bool undo = i % 6 == 5 && doc->can_undo();
        if (undo) {
            doc->undo();
        } else {
            std::uniform_real_distribution<float> x(0, float(w)), y(0, float(h)), c(0, 1);
            Operation op;
            op.kind = OperationKind::Stroke;
            op.colour.flat = {c(random), c(random), c(random), 1};
            op.brush = {.radius = 2 + 6 * c(random), .hardness = c(random)};
            for (int k = 0; k < 4; ++k)
                op.samples.push_back({.x = x(random), .y = y(random), .pressure = c(random)});
            op.seed = random();
            doc->apply(op);
        }
        fmt::print("next {:016x}\n", picture_digest(doc->canvas()));
        std::fflush(stdout);
        if (undo)
            journal.append_undo();
        else
            journal.append_apply(doc->operations().back());
        fmt::print("done\n");
        std::fflush(stdout);
        if (saving.valid() && saving.wait_for(std::chrono::seconds(0)) == std::future_status::ready)
            finish_save();
        if (save_every > 0 && i % save_every == save_every - 1 && !saving.valid()) {
            saving_mark = journal.mark();
            auto snapshot =
                std::make_shared<DocumentSnapshot>(snapshot_document(*doc, saving_mark));
            fmt::print("saving\n");
            std::fflush(stdout);
            saving = std::async(std::launch::async,
                                [snapshot, file] { return save_document(*snapshot, file); });
        }
    }
    if (saving.valid())
        finish_save();
}

} // namespace

void add_document_command(CLI::App& app) {
    CLI::App* group = app.add_subcommand(
        "document", "Documents (.capriccio): the input, the canvas, the model and the history");
    group->require_subcommand(1);

    struct NewArgs {
        std::string input, output;
        LoadFlags load;
    };
    auto n = std::make_shared<NewArgs>();
    CLI::App* c = group->add_subcommand("new", "Start a document from an image with depth");
    c->add_option("input", n->input, "Any file `info` reads with depth")->required();
    c->add_option("-o,--output", n->output, "The document (.capriccio)")->required();
    n->load.add_to(*c);
    c->callback([n] {
        Document doc(load_epix(n->input, n->load.finish()));
        attach_geometry(doc);
        save_document(doc, n->output);
        fmt::print("wrote {} ({}x{})\n", n->output, doc.canvas().width(), doc.canvas().height());
    });

    auto info_file = std::make_shared<std::string>();
    c = group->add_subcommand("info", "What a document holds: its history and checkpoints");
    c->add_option("document", *info_file, "The document (.capriccio)")->required();
    c->callback([info_file] {
        DocumentFileInfo info;
        const auto doc = open_document(*info_file, {.verify = true}, &info);
        fmt::print("{}: {}x{}, {} operations applied, {} to redo, generation {}\n", *info_file,
                   doc->canvas().width(), doc->canvas().height(), doc->operations().size(),
                   doc->undone_operations().size(), info.generation);
        for (const std::string& name : doc->checkpoint_names())
            fmt::print("checkpoint {}\n", name);
        if (std::filesystem::exists(journal_path(*info_file)))
            fmt::print("a journal is beside it: `capriccio recover {}` restores the unsaved "
                       "work\n",
                       *info_file);
    });

    struct UndoArgs {
        std::string file;
        int steps = 1;
        bool redo = false;
    };
    auto u = std::make_shared<UndoArgs>();
    c = group->add_subcommand("undo", "Undo (or --redo) steps of a saved document, in place");
    c->add_option("document", u->file, "The document (.capriccio)")->required();
    c->add_option("-n,--steps", u->steps, "How many steps");
    c->add_flag("--redo", u->redo, "Redo instead");
    c->callback([u] {
        auto doc = open_document(u->file);
        int done = 0;
        while (done < u->steps && (u->redo ? doc->redo() : doc->undo()))
            ++done;
        save_document(*doc, u->file);
        fmt::print("{} {} step(s); {} applied, {} to redo\n", u->redo ? "redid" : "undid", done,
                   doc->operations().size(), doc->undone_operations().size());
    });

    struct ExportArgs {
        std::string file, output;
        ExportOptions options;
    };
    auto e = std::make_shared<ExportArgs>();
    c = group->add_subcommand("export", "Write a document for other programs: PNG, TIFF, JPEG, "
                                        "EXR (with depth and materials) or layered OpenRaster");
    c->add_option("document", e->file, "The document (.capriccio)")->required();
    c->add_option("-o,--output", e->output, ".png .tif .jpg .exr or .ora")->required();
    c->add_option("--bits", e->options.bits, "PNG/TIFF: 8 or 16 bits per channel");
    c->add_option("--dpi", e->options.dpi, "Print resolution written into the file");
    c->add_option("--quality", e->options.jpeg_quality, "JPEG quality, 1 to 100");
    c->add_flag("--alpha", e->options.keep_alpha, "PNG/TIFF: keep alpha (else white paper)");
    c->callback([e] {
        export_document(*open_document(e->file), e->output, e->options);
        fmt::print("wrote {}\n", e->output);
    });

    struct SessionArgs {
        std::string file;
        int steps = 50, save_every = 0;
        std::uint32_t seed = 1;
    };
    auto s = std::make_shared<SessionArgs>();
    c = group->add_subcommand("session", "A scripted painting session (for the crash test)");
    c->group(""); // hidden
    c->add_option("document", s->file)->required();
    c->add_option("--steps", s->steps);
    c->add_option("--save-every", s->save_every);
    c->add_option("--seed", s->seed);
    c->callback([s] { run_session(s->file, s->steps, s->save_every, s->seed); });
}

void add_recover_command(CLI::App& app) {
    struct Args {
        std::string file, output;
    };
    auto args = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand(
        "recover", "Restore the unsaved work of a document from the journal beside it");
    c->add_option("document", args->file,
                  "The document (.capriccio), or the picture the app journalled before its first "
                  "save")
        ->required();
    c->add_option("-o,--output", args->output,
                  "Where to save it (default: the document; for a picture, NAME.capriccio "
                  "beside it, never over it)");
    c->callback([args] {
        const auto journal = journal_path(args->file);
        if (!std::filesystem::exists(journal))
            throw FileError(journal.string(), "no journal: there is nothing to recover");
        RecoveredDocument r = recover_journal(journal);
        const bool picture = !is_document_file(args->file);
        const std::string default_out =
            picture ? without_picture_extensions(args->file).string() + ".capriccio" : args->file;
        const std::string out = args->output.empty() ? default_out : args->output;
        if (picture && std::filesystem::exists(out) && std::filesystem::exists(args->file) &&
            std::filesystem::equivalent(out, args->file))
            throw ParameterError("recover: " + out +
                                 " is the picture; a document is not "
                                 "written over it (give -o NAME.capriccio)");
        save_document(*r.document, out);
        if (out == default_out)
            std::filesystem::remove(journal);
        fmt::print("recovered {} change(s) into {}{}\n", r.events, out,
                   r.damaged_tail ? " (the last, cut short by the crash, is lost)" : "");
    });
}

} // namespace capriccio::cli
