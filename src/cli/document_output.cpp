// Where every painting verb writes its result: a picture, or an EPix that keeps the modelled
// depth and materials with the canvas as its colour, ready for another pass (re-rendering).
#include "capriccio/document/document_file.h"
#include "capriccio/io/epix_file.h"
#include "capriccio/io/image_export.h"
#include "commands.h"

namespace capriccio::cli {

void write_document(const Document& document, const std::string& output) {
    if (output.ends_with(".capriccio"))
        save_document(document, output);
    else if (output.size() > 9 && output.ends_with(".epix.exr"))
        save_epix(document.model_epix(true), output);
    else
        save_display_image(document.canvas(), output);
}

} // namespace capriccio::cli
