#include "io/intrinsics_json.h"

#include "capriccio/core/error.h"
#include "io/import_support.h"

#include <array>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

namespace capriccio::io {
namespace {

// A sidecar of intrinsics is a few hundred bytes; anything far larger is not one.
constexpr std::uintmax_t kMaxJsonBytes = 1 << 20;

std::string read_text(const std::filesystem::path& path) {
    const std::string p = path.string();
    check_readable_file(path);
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    if (!ec && size > kMaxJsonBytes)
        throw FormatError(p, "is " + std::to_string(size) +
                                 " bytes, too large for an intrinsics JSON file");
    std::ifstream f(path, std::ios::binary);
    if (!f)
        throw FileError(p, "cannot be opened for reading");
    std::string text{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
    if (f.bad())
        throw FileError(p, "cannot be read");
    return text;
}

int read_size(const nlohmann::json& j, const char* key, const std::string& p) {
    const auto it = j.find(key);
    if (it == j.end())
        throw FormatError(p, std::string("intrinsics JSON has no \"") + key + "\"");
    if (!it->is_number_integer() || it->get<long long>() <= 0 || it->get<long long>() > (1LL << 30))
        throw FormatError(p, std::string("intrinsics JSON \"") + key +
                                 "\" must be a positive integer");
    return int(it->get<long long>());
}

} // namespace

CameraIntrinsicsCv read_intrinsics_json(const std::filesystem::path& path, int expected_width,
                                        int expected_height) {
    const std::string p = path.string();
    const std::string text = read_text(path);
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw FormatError(p, std::string("not valid JSON (") + e.what() + ")");
    }
    if (!j.is_object())
        throw FormatError(p, "intrinsics JSON must be an object with width, height and "
                             "intrinsic_matrix");
    const int width = read_size(j, "width", p);
    const int height = read_size(j, "height", p);

    const auto m = j.find("intrinsic_matrix");
    if (m == j.end())
        throw FormatError(p, "intrinsics JSON has no \"intrinsic_matrix\"");
    if (!m->is_array() || m->size() != 9)
        throw FormatError(p, "\"intrinsic_matrix\" must be an array of 9 numbers");
    std::array<double, 9> a{};
    for (std::size_t i = 0; i < 9; ++i) {
        if (!(*m)[i].is_number())
            throw FormatError(p, "\"intrinsic_matrix\" must be an array of 9 numbers");
        a[i] = (*m)[i].get<double>();
        if (!std::isfinite(a[i]))
            throw FormatError(p, "\"intrinsic_matrix\" holds a value that is not finite");
    }
    // Column-major: element (row r, column c) is a[3c + r]; the last row must be (0, 0, 1).
    if (a[2] != 0 || a[5] != 0 || a[8] != 1) {
        if (a[6] == 0 && a[7] == 0 && a[2] != 0 && a[5] != 0 && a[8] == 1)
            throw FormatError(p, "\"intrinsic_matrix\" looks row-major; Open3D stores it "
                                 "column-major: [fx, 0, 0, 0, fy, 0, cx, cy, 1]");
        throw FormatError(p, "\"intrinsic_matrix\" is not a pinhole matrix (its last row must "
                             "be 0 0 1)");
    }
    if (a[1] != 0 || a[3] != 0)
        throw FormatError(p, "\"intrinsic_matrix\" has skew, which is not supported");
    const CameraIntrinsicsCv k{.fx = a[0], .fy = a[4], .cx = a[6], .cy = a[7]};
    if (!(k.fx > 0) || !(k.fy > 0))
        throw FormatError(p, "\"intrinsic_matrix\" focal lengths must be positive");

    if (width != expected_width || height != expected_height)
        throw FormatError(p, "intrinsics are for a " + std::to_string(width) + "x" +
                                 std::to_string(height) + " image but the image is " +
                                 std::to_string(expected_width) + "x" +
                                 std::to_string(expected_height));
    return k;
}

bool is_intrinsics_json(const std::filesystem::path& path) noexcept {
    try {
        const nlohmann::json j = nlohmann::json::parse(read_text(path), nullptr, false);
        return j.is_object() && j.contains("intrinsic_matrix");
    } catch (const std::exception&) {
        return false;
    }
}

} // namespace capriccio::io
