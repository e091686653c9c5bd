// Hostile and truncated report descriptors: the parser gives FormatError or a result, never
// reads out of bounds, and what it returns stays inside the reports it describes. Every real
// descriptor of the data set (or a built-in one when it is absent) is truncated at every
// length and mutated many times; run under ASan in the sanitizer build.
#include "capriccio/core/error.h"
#include "capriccio/tablet/hex_records.h"
#include "capriccio/tablet/hid_descriptor.h"
#include "capriccio/tablet/pen_decoder.h"

#include "tablet_test_support.h"
#include "test_support.h"

#include <random>

#include <gtest/gtest.h>

namespace capriccio::tablet {
namespace {

// The Huion HS610 pen interface (also in ../shared/data/hid), so the test runs without the data.
const std::vector<std::uint8_t> kHs610 = read_hex_descriptors(
    "05 0D 09 02 A1 01 85 0A 09 20 A1 00 09 42 09 44 09 45 09 3C 15 00 25 01 75 01 95 06 81 02 "
    "09 32 75 01 95 01 81 02 81 03 05 01 09 30 09 31 55 0D 65 33 26 FF 7F 35 00 46 00 08 75 10 "
    "95 02 81 02 05 0D 09 30 26 FF 1F 75 10 95 01 81 02 09 3D 09 3E 15 81 25 7F 75 08 95 02 81 "
    "02 C0 C0")[0];

/// Parses `bytes` and decodes a few reports; true when it parsed.
bool exercise(const std::vector<std::uint8_t>& bytes, std::mt19937& rng) {
    ReportDescriptor d;
    try {
        d = parse_report_descriptor(bytes);
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("report descriptor"), std::string::npos);
        return false;
    }
    for (const PenReportLayout& l : d.pen_reports) {
        EXPECT_LE(l.size_bytes, kMaxReportBytes);
        for (const PenField& f : l.fields)
            EXPECT_LE(f.end_bit(), l.size_bytes * 8);
    }
    const PenDecoder decoder(d.pen_reports, {.tilt_degrees = 60, .pressure_big_endian = true});
    for (int i = 0; i < 4; ++i) {
        std::vector<std::uint8_t> r(rng() % 24);
        for (auto& b : r)
            b = std::uint8_t(rng());
        if (!r.empty() && !d.pen_reports.empty())
            r[0] = d.pen_reports[rng() % d.pen_reports.size()].report_id;
        if (const auto s = decoder.decode(r, 0)) {
            EXPECT_GE(s->x, 0.0);
            EXPECT_LE(s->x, 1.0);
            EXPECT_GE(s->pressure, 0.0f);
            EXPECT_LE(s->pressure, 1.0f);
        }
    }
    return true;
}

std::vector<std::vector<std::uint8_t>> corpus() {
    std::vector<std::vector<std::uint8_t>> out{kHs610};
    const auto root = test::shared_data();
    if (root.empty() || !std::filesystem::exists(root / "hid/linuxwacom-wacom-hid-descriptors"))
        return out;
    for (const auto& e : std::filesystem::recursive_directory_iterator(
             root / "hid/linuxwacom-wacom-hid-descriptors"))
        if (e.is_regular_file() && e.path().filename().string().ends_with(".hid.bin"))
            out.push_back(test::descriptors_of(e.path()).at(0));
    return out;
}

TEST(TabletRobustness, EveryTruncationIsAnErrorOrAValidPrefix) {
    std::mt19937 rng(7);
    int errors = 0, total = 0;
    for (const auto& d : corpus()) {
        for (std::size_t n = 0; n < d.size(); ++n) {
            // A copy of exactly n bytes, so ASan catches any read past the end.
            const std::vector<std::uint8_t> cut(d.begin(), d.begin() + std::ptrdiff_t(n));
            errors += !exercise(cut, rng);
            ++total;
        }
    }
    // Most cuts land inside a collection or an item: those must be refused.
    EXPECT_GT(errors, total / 2);
    EXPECT_TRUE(exercise(kHs610, rng));
}

TEST(TabletRobustness, MutatedDescriptorsNeverCrash) {
    std::mt19937 rng(12345);
    const auto all = corpus();
    int parsed = 0;
    for (int round = 0; round < 20000; ++round) {
        std::vector<std::uint8_t> d = all[rng() % all.size()];
        const int edits = 1 + int(rng() % 8);
        for (int e = 0; e < edits && !d.empty(); ++e) {
            const std::size_t at = rng() % d.size();
            switch (rng() % 4) {
            case 0:
                d[at] = std::uint8_t(rng());
                break; // flip a byte
            case 1:
                d.erase(d.begin() + std::ptrdiff_t(at));
                break; // drop one
            case 2:
                d.insert(d.begin() + std::ptrdiff_t(at), std::uint8_t(rng()));
                break;
            default:
                d[at] ^= std::uint8_t(1u << (rng() % 8));
                break; // flip a bit
            }
        }
        parsed += exercise(d, rng);
    }
    EXPECT_GT(parsed, 0);
}

TEST(TabletRobustness, HostileDeclarationsAreRefused) {
    using Bytes = std::vector<std::uint8_t>;
    const auto refuses = [](const Bytes& b) {
        EXPECT_THROW(parse_report_descriptor(b), FormatError);
    };
    refuses({0xC0});                                     // End Collection without Collection
    refuses({0xB4});                                     // Pop without Push
    refuses({0xA1, 0x01});                               // a collection never closed
    refuses({0x27, 0xFF, 0xFF});                         // a 4-byte item cut short
    refuses({0xFE, 0x10, 0x00});                         // a long item cut short
    refuses({0x85, 0x00});                               // report id 0
    refuses({0x75, 0x20, 0x96, 0xFF, 0xFF, 0x81, 0x02}); // 65535 x 32 bits: too long a report
    Bytes deep;
    for (int i = 0; i < 100; ++i)
        deep.insert(deep.end(), {0xA1, 0x00});
    refuses(deep); // nested too deep
    Bytes pushes(20, 0xA4);
    refuses(pushes); // Push too deep
    // Many usages and a huge Usage Maximum are bounded, not expanded.
    Bytes usages{0x05, 0x0D, 0x19, 0x00, 0x2A, 0xFF, 0xFF, 0x75, 0x01, 0x95, 0x10, 0x81, 0x02};
    EXPECT_NO_THROW(parse_report_descriptor(usages));
}

TEST(TabletRobustness, HexTextErrorsNameTheLine) {
    try {
        read_hex_records("0A C0 00\n0A ZZ 00\n", "pen.txt");
        FAIL() << "no error";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("pen.txt"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos);
    }
}

TEST(TabletRobustness, HexRecordsReadEveryFormat) {
    const auto plain = read_hex_records("# comment\n0a c0 01\n\n1.5 0A 81 02\n3: 0x0a 00\n");
    ASSERT_EQ(plain.size(), 3u);
    EXPECT_FALSE(plain[0].time);
    EXPECT_EQ(plain[0].bytes, (std::vector<std::uint8_t>{0x0A, 0xC0, 0x01}));
    EXPECT_DOUBLE_EQ(*plain[1].time, 1.5);
    EXPECT_DOUBLE_EQ(*plain[2].time, 3.0);
    EXPECT_EQ(plain[2].bytes, (std::vector<std::uint8_t>{0x0A, 0x00}));
    const auto dump = read_hex_records(
        "003:005:001:STREAM             1556676434.013064\n 0A C0 49 35\n 41 3E\n\n"
        "003:005:000:STREAM 2.0\n 08 80\n");
    ASSERT_EQ(dump.size(), 2u);
    EXPECT_EQ(dump[0].interface, 1);
    EXPECT_EQ(dump[0].bytes.size(), 6u); // a report wrapped over two lines
    EXPECT_DOUBLE_EQ(*dump[0].time, 1556676434.013064);
    EXPECT_EQ(dump[1].interface, 0);
    const auto rec = read_hex_records("R: 2 05 0d\nN: x\nE: 0.578620 8 02 91 9d 04 c6 02 40 00\n");
    ASSERT_EQ(rec.size(), 1u);
    EXPECT_EQ(rec[0].bytes.size(), 8u);
    const auto descs = read_hex_descriptors(
        "001:002:000:DESCRIPTOR 1.0\n 05 0D\n\n001:002:001:DESCRIPTOR 1.0\n 05 01 09 02\n");
    ASSERT_EQ(descs.size(), 2u);
    EXPECT_EQ(descs[1].size(), 4u);
    const std::string binary{'\x05', '\x0d', '\x09', '\x02'};
    EXPECT_EQ(read_descriptor_file_contents(binary, "x.hid.bin").at(0).size(), 4u);
    const auto strings = read_string_descriptors("M 48 00\nS C8 13 03 70 C6\nS 64 0E 03\n");
    EXPECT_EQ(strings.at(200), (std::vector<std::uint8_t>{0x13, 0x03, 0x70, 0xC6}));
    EXPECT_EQ(strings.at(100).size(), 2u);
}

} // namespace
} // namespace capriccio::tablet
