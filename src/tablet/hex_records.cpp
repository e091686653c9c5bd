#include "capriccio/tablet/hex_records.h"

#include "capriccio/core/error.h"

#include <algorithm>
#include <cctype>
#include <charconv>

namespace capriccio::tablet {
namespace {

std::vector<std::string_view> tokens_of(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])))
            ++i;
        const std::size_t start = i;
        while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i])))
            ++i;
        if (i > start)
            out.push_back(line.substr(start, i - start));
    }
    return out;
}

std::vector<std::string_view> lines_of(std::string_view text) {
    std::vector<std::string_view> out;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        out.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    return out;
}

std::optional<std::uint8_t> hex_byte(std::string_view t) {
    if (t.size() > 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X'))
        t.remove_prefix(2);
    if (t.empty() || t.size() > 2)
        return std::nullopt;
    unsigned v = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v, 16);
    if (ec != std::errc{} || p != t.data() + t.size())
        return std::nullopt;
    return std::uint8_t(v);
}

std::optional<double> number(std::string_view t) {
    if (!t.empty() && t.back() == ':')
        t.remove_suffix(1);
    double v = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc{} || p != t.data() + t.size())
        return std::nullopt;
    return v;
}

void append_hex(std::vector<std::uint8_t>& out, const std::vector<std::string_view>& tokens,
                std::size_t from, const std::string& source, std::size_t line) {
    for (std::size_t i = from; i < tokens.size(); ++i) {
        const auto b = hex_byte(tokens[i]);
        if (!b)
            throw FormatError(source, "line " + std::to_string(line) + ": '" +
                                          std::string(tokens[i]) + "' is not a hex byte");
        out.push_back(*b);
    }
}

/// usbhid-dump's header "bus:dev:iface:KIND  time": KIND, interface and time.
struct DumpHeader {
    std::string_view kind;
    int interface = -1;
    std::optional<double> time;
};

std::optional<DumpHeader> dump_header(const std::vector<std::string_view>& tokens) {
    if (tokens.empty())
        return std::nullopt;
    // "bus:dev:iface:KIND"; some recordings lost the leading fields ("000:DESCRIPTOR").
    const std::string_view t = tokens[0];
    const std::size_t last = t.rfind(':');
    if (last == t.npos || last + 1 >= t.size())
        return std::nullopt;
    DumpHeader h;
    h.kind = t.substr(last + 1);
    if (h.kind != "STREAM" && h.kind != "DESCRIPTOR")
        return std::nullopt;
    const std::size_t before = t.rfind(':', last - 1 < t.size() ? last - 1 : 0);
    const std::string_view iface =
        before == t.npos || last == 0 ? t.substr(0, last) : t.substr(before + 1, last - before - 1);
    std::from_chars(iface.data(), iface.data() + iface.size(), h.interface);
    if (tokens.size() > 1)
        h.time = number(tokens[1]);
    return h;
}

bool skip(const std::vector<std::string_view>& tokens) {
    return tokens.empty() || tokens[0].front() == '#';
}

} // namespace

std::vector<HexRecord> read_hex_records(std::string_view text, const std::string& source) {
    std::vector<HexRecord> out;
    bool in_dump = false; // the lines after a STREAM header belong to its record
    const auto lines = lines_of(text);
    for (std::size_t n = 0; n < lines.size(); ++n) {
        const auto tokens = tokens_of(lines[n]);
        if (skip(tokens)) {
            in_dump = false;
            continue;
        }
        if (const auto h = dump_header(tokens)) {
            in_dump = h->kind == "STREAM";
            if (in_dump)
                out.push_back({.time = h->time, .interface = h->interface});
            continue;
        }
        if (in_dump) {
            append_hex(out.back().bytes, tokens, 0, source, n + 1);
            continue;
        }
        if (tokens[0] == "E:") { // hid-recorder: E: time length bytes
            if (tokens.size() < 3)
                throw FormatError(source, "line " + std::to_string(n + 1) + ": short E: line");
            HexRecord r{.time = number(tokens[1])};
            append_hex(r.bytes, tokens, 3, source, n + 1);
            out.push_back(std::move(r));
            continue;
        }
        if (tokens[0].size() == 2 && tokens[0][1] == ':' &&
            std::isalpha(static_cast<unsigned char>(tokens[0][0])))
            continue; // other hid-recorder lines (R:, N:, P:, I:, D:)
        HexRecord r;
        std::size_t from = 0;
        if (tokens[0].find('.') != tokens[0].npos || tokens[0].back() == ':') {
            r.time = number(tokens[0]);
            if (!r.time)
                throw FormatError(source, "line " + std::to_string(n + 1) + ": '" +
                                              std::string(tokens[0]) + "' is not a timestamp");
            from = 1;
        }
        append_hex(r.bytes, tokens, from, source, n + 1);
        if (!r.bytes.empty())
            out.push_back(std::move(r));
    }
    return out;
}

std::vector<std::vector<std::uint8_t>> read_hex_descriptors(std::string_view text,
                                                            const std::string& source) {
    std::vector<std::vector<std::uint8_t>> out;
    bool framed = false, in_block = false;
    std::vector<std::uint8_t> all;
    const auto lines = lines_of(text);
    for (std::size_t n = 0; n < lines.size(); ++n) {
        const auto tokens = tokens_of(lines[n]);
        if (skip(tokens)) {
            in_block = false;
            continue;
        }
        if (const auto h = dump_header(tokens)) {
            framed = true;
            in_block = h->kind == "DESCRIPTOR";
            if (in_block)
                out.emplace_back();
            continue;
        }
        if (tokens[0] == "R:") { // hid-recorder: R: length bytes
            framed = true;
            std::vector<std::uint8_t> d;
            append_hex(d, tokens, 2, source, n + 1);
            out.push_back(std::move(d));
            continue;
        }
        if (tokens[0].size() == 2 && tokens[0][1] == ':')
            continue;
        if (in_block)
            append_hex(out.back(), tokens, 0, source, n + 1);
        else if (!framed)
            append_hex(all, tokens, 0, source, n + 1);
    }
    if (!framed && !all.empty())
        out.push_back(std::move(all));
    return out;
}

std::vector<std::vector<std::uint8_t>> read_descriptor_file_contents(std::string_view contents,
                                                                     const std::string& source) {
    const bool text = std::all_of(contents.begin(), contents.end(), [](char c) {
        const auto u = static_cast<unsigned char>(c);
        return u == '\n' || u == '\r' || u == '\t' || (u >= 0x20 && u < 0x7F);
    });
    if (!text)
        return {std::vector<std::uint8_t>(contents.begin(), contents.end())};
    return read_hex_descriptors(contents, source);
}

std::map<int, std::vector<std::uint8_t>> read_string_descriptors(std::string_view text) {
    std::map<int, std::vector<std::uint8_t>> out;
    for (const std::string_view line : lines_of(text)) {
        const auto tokens = tokens_of(line);
        if (tokens.size() < 3 || tokens[0] != "S")
            continue;
        const auto index = hex_byte(tokens[1]);
        if (!index)
            continue;
        std::vector<std::uint8_t> bytes;
        bool ok = true;
        for (std::size_t i = 2; i < tokens.size() && ok; ++i) {
            const auto b = hex_byte(tokens[i]);
            ok = b.has_value();
            if (ok)
                bytes.push_back(*b);
        }
        if (ok)
            out[*index] = std::move(bytes);
    }
    return out;
}

std::string to_hex(const std::vector<std::uint8_t>& bytes) {
    static constexpr char digits[] = "0123456789abcdef";
    std::string s;
    for (std::size_t i = 0; i < bytes.size(); ++i) {
        if (i)
            s += ' ';
        s += digits[bytes[i] >> 4];
        s += digits[bytes[i] & 0xF];
    }
    return s;
}

} // namespace capriccio::tablet
