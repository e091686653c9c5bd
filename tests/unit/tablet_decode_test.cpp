// Recorded pen reports from real tablets (../shared/data/hid) decoded through their own report
// descriptors, quirks and vendor protocols: positions, pressures, tilt and buttons as recorded.
#include "capriccio/core/error.h"
#include "capriccio/tablet/hid_descriptor.h"
#include "capriccio/tablet/pen_decoder.h"
#include "capriccio/tablet/tablet_quirks.h"
#include "capriccio/tablet/vendor_protocols.h"

#include "tablet_test_support.h"
#include "test_support.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace capriccio::tablet {
namespace {

using test::decode_all;
using test::descriptors_of;
using test::read_file_text;

struct Ranges {
    std::int64_t p_min = INT64_MAX, p_max = INT64_MIN;
    float tx_min = 1e9f, tx_max = -1e9f, ty_min = 1e9f, ty_max = -1e9f;
    std::int64_t x_min = INT64_MAX, x_max = INT64_MIN;
};

Ranges ranges_of(const std::vector<PenSample>& samples) {
    Ranges r;
    for (const PenSample& s : samples) {
        r.p_min = std::min(r.p_min, s.pressure_raw);
        r.p_max = std::max(r.p_max, s.pressure_raw);
        r.tx_min = std::min(r.tx_min, s.tilt_x);
        r.tx_max = std::max(r.tx_max, s.tilt_x);
        r.ty_min = std::min(r.ty_min, s.tilt_y);
        r.ty_max = std::max(r.ty_max, s.tilt_y);
        r.x_min = std::min(r.x_min, s.x_raw);
        r.x_max = std::max(r.x_max, s.x_raw);
    }
    return r;
}

PenDecoder descriptor_decoder(const std::filesystem::path& file, std::uint16_t vid = 0,
                              std::uint16_t pid = 0) {
    return PenDecoder(parse_report_descriptor(descriptors_of(file).at(0)).pen_reports,
                      quirks_for(vid, pid));
}

TEST(TabletDecode, HuionHs610FirmwareModePressureAndTilt) {
    CAPRICCIO_REQUIRE_DATA("hid/digimend-tablets/Huion_HS610/dumps/default/pen_tilt.txt");
    const auto dir = data_root / "hid/digimend-tablets/Huion_HS610";
    const PenDecoder decoder = descriptor_decoder(dir / "rd/original1.txt", 0x256C, 0x006D);

    const auto pressure = decode_all(decoder, dir / "dumps/default/pen_pressure.txt");
    ASSERT_EQ(pressure.size(), 1327u); // every packet is a pen report
    // The first packet: 0A C0 49 35 41 3E 00 00 DC EA, hovering.
    const PenSample& first = pressure.front();
    EXPECT_EQ(first.report_id, 10);
    EXPECT_TRUE(first.in_range);
    EXPECT_FALSE(first.tip);
    EXPECT_EQ(first.x_raw, 0x3549);
    EXPECT_EQ(first.y_raw, 0x3E41);
    EXPECT_NEAR(first.x, 0x3549 / 32767.0, 1e-12);
    EXPECT_FLOAT_EQ(first.tilt_x, -36);
    EXPECT_FLOAT_EQ(first.tilt_y, -22);
    EXPECT_DOUBLE_EQ(first.time, 1556676434.013064);
    const Ranges p = ranges_of(pressure);
    EXPECT_EQ(p.p_min, 0);
    EXPECT_EQ(p.p_max, 8191); // the declared logical maximum is reached
    const auto full = std::find_if(pressure.begin(), pressure.end(),
                                   [](const PenSample& s) { return s.pressure_raw == 8191; });
    EXPECT_FLOAT_EQ(full->pressure, 1.0f);
    EXPECT_TRUE(full->tip);
    // Pressure without tip never happens; tip without pressure is allowed (the switch leads).
    for (const PenSample& s : pressure)
        EXPECT_TRUE(s.tip || s.pressure_raw == 0);

    const Ranges t = ranges_of(decode_all(decoder, dir / "dumps/default/pen_tilt.txt"));
    EXPECT_FLOAT_EQ(t.tx_min, -60);
    EXPECT_FLOAT_EQ(t.tx_max, 60);
    EXPECT_FLOAT_EQ(t.ty_min, -58);
    EXPECT_FLOAT_EQ(t.ty_max, 60);
}

TEST(TabletDecode, HuionHs610SideButtons) {
    CAPRICCIO_REQUIRE_DATA("hid/digimend-tablets/Huion_HS610/dumps/default/pen_buttons.txt");
    const auto dir = data_root / "hid/digimend-tablets/Huion_HS610";
    const PenDecoder decoder = descriptor_decoder(dir / "rd/original1.txt", 0x256C, 0x006D);
    const auto samples = decode_all(decoder, dir / "dumps/default/pen_buttons.txt");
    std::uint32_t seen = 0;
    for (const PenSample& s : samples) {
        seen |= s.buttons;
        EXPECT_EQ(s.pressure_raw, 0);         // buttons pressed while hovering
        EXPECT_LE(std::abs(s.tilt_x), 60.0f); // 120 in the recording: clamped by the quirk
    }
    EXPECT_TRUE(seen & kBarrel1);
}

TEST(TabletDecode, HuionHs610VendorModeThroughTheParameterString) {
    CAPRICCIO_REQUIRE_DATA("hid/digimend-tablets/Huion_HS610/probe.txt");
    const auto dir = data_root / "hid/digimend-tablets/Huion_HS610";
    const VendorProtocol* huion = find_vendor_protocol(0x256C, 0x006D);
    ASSERT_NE(huion, nullptr);
    EXPECT_EQ(huion->name, "huion-v2");
    const auto strings = read_string_descriptors(read_file_text(dir / "probe.txt"));
    ASSERT_TRUE(strings.count(200));
    const VendorParameters params = parse_parameters(huion->parameters.at(0), strings.at(200));
    EXPECT_EQ(params.x_max, 50800);
    EXPECT_EQ(params.y_max, 31750);
    EXPECT_EQ(params.pressure_max, 8191);
    EXPECT_EQ(params.resolution_lpi, 5080);
    const PenDecoder decoder = vendor_decoder(*huion, params, quirks_for(0x256C, 0x006D));
    EXPECT_NEAR(decoder.capabilities().width_mm, 254.0, 0.01); // 10 in at 5080 lpi

    const std::vector<std::uint8_t> example{0x08, 0x81, 0x0D, 0x52, 0x64, 0x3A,
                                            0xAA, 0x00, 0x00, 0x00, 0xF9, 0x00};
    const auto s = decoder.decode(example, 0);
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->tip);
    EXPECT_TRUE(s->in_range);
    EXPECT_EQ(s->x_raw, 21005);
    EXPECT_EQ(s->y_raw, 14948);
    EXPECT_EQ(s->pressure_raw, 170);
    EXPECT_FLOAT_EQ(s->tilt_x, -7);
    EXPECT_FLOAT_EQ(s->tilt_y, 0);
    EXPECT_NEAR(s->pressure, 170.0f / 8191.0f, 1e-7f);

    const Ranges p = ranges_of(decode_all(decoder, dir / "dumps/enabled/pen_pressure.txt"));
    EXPECT_EQ(p.p_max, 8191);
    EXPECT_LE(p.x_max, 50800);
    const Ranges t = ranges_of(decode_all(decoder, dir / "dumps/enabled/pen_tilt.txt"));
    EXPECT_FLOAT_EQ(t.tx_min, -60);
    EXPECT_FLOAT_EQ(t.tx_max, 60);

    // Pad (0xE0) and dial (0xF0) packets on the same report id are not pen samples.
    const auto dials = read_hex_records(read_file_text(dir / "dumps/enabled/frame_dials.txt"));
    ASSERT_FALSE(dials.empty());
    for (const HexRecord& r : dials)
        EXPECT_FALSE(decoder.decode(r.bytes, 0)) << to_hex(r.bytes);
    // Buttons: 0x82 and 0x84 give the two side buttons.
    std::uint32_t seen = 0;
    for (const PenSample& b : decode_all(decoder, dir / "dumps/enabled/pen_buttons.txt"))
        seen |= b.buttons;
    EXPECT_EQ(seen, kBarrel1 | kBarrel2);
}

TEST(TabletDecode, XpPenStar06PressureFromTheMouseCollection) {
    CAPRICCIO_REQUIRE_DATA("hid/digimend-tablets/XP-Pen_Star_06/dumps/pen_pressure.txt");
    const auto dir = data_root / "hid/digimend-tablets/XP-Pen_Star_06";
    const PenDecoder decoder = descriptor_decoder(dir / "rd/original0.txt");
    const auto samples = decode_all(decoder, dir / "dumps/pen_pressure.txt");
    EXPECT_EQ(samples.size(), 6635u);
    const Ranges r = ranges_of(samples);
    EXPECT_EQ(r.p_min, 0);
    EXPECT_EQ(r.p_max, 8191);
    EXPECT_EQ(r.x_min, 14856);
    EXPECT_EQ(r.x_max, 15071);
    // Button 1 is the tip here, and it agrees with pressure.
    for (const PenSample& s : samples)
        if (s.pressure_raw > 0) {
            EXPECT_TRUE(s.tip);
        }
}

TEST(TabletDecode, ThirteenBitPressureIgnoresThePaddingAfterIt) {
    const char* rel = "hid/linuxwacom-wacom-hid-descriptors/XP-Pen Deco Mini 4/sysinfo.ixRe9fapJd/"
                      "0003:28BD:0929.0009.hid.bin";
    CAPRICCIO_REQUIRE_DATA(rel);
    const PenDecoder decoder = descriptor_decoder(data_root / rel);
    // Report 7: tip + in range, X 20320, Y 100, pressure 4097 (13 bits from bit 48), then
    // padding bits all set: they must not leak into the pressure.
    std::vector<std::uint8_t> r{0x07, 0x21, 0x60, 0x4F, 0x64, 0x00, 0x00, 0x00, 0x00, 0x00};
    const std::uint32_t pressure = 4097;
    r[6] = std::uint8_t(pressure & 0xFF);
    r[7] = std::uint8_t((pressure >> 8) | 0xE0); // bits 13..15 of the word are padding
    r[8] = r[9] = 0xFF;
    const auto s = decoder.decode(r, 0);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->pressure_raw, 4097);
    EXPECT_NEAR(s->pressure, 4097.0f / 8191.0f, 1e-6f);
    EXPECT_EQ(s->x_raw, 20320);
    EXPECT_DOUBLE_EQ(s->x, 1.0);
    EXPECT_TRUE(s->tip);
    EXPECT_TRUE(s->in_range);
    // A report cut inside the pressure field is refused, not read past its end.
    r.resize(7);
    EXPECT_FALSE(decoder.decode(r, 0));
}

TEST(TabletDecode, WacomPenPartnerNativeProtocol) {
    const char* rel = "hid/linuxwacom-wacom-hid-descriptors/Wacom PenPartner/hidrecord.txt";
    CAPRICCIO_REQUIRE_DATA(rel);
    const VendorProtocol* wacom = find_vendor_protocol(0x056A, 0x0061);
    ASSERT_NE(wacom, nullptr);
    EXPECT_EQ(wacom->init, InitKind::SetFeature);
    EXPECT_EQ(wacom->init_report, (std::vector<std::uint8_t>{0x02, 0x02}));
    const auto params = fixed_parameters(*wacom, 0x0061);
    ASSERT_TRUE(params);
    const PenDecoder decoder = vendor_decoder(*wacom, *params);
    const auto samples = decode_all(decoder, data_root / rel);
    EXPECT_EQ(samples.size(), 757u); // the 117 reports of id 0x63 are not pen reports
    const auto it = std::find_if(samples.begin(), samples.end(),
                                 [](const PenSample& s) { return s.time == 0.578620; });
    ASSERT_NE(it, samples.end());
    EXPECT_TRUE(it->in_range);
    EXPECT_TRUE(it->tip);
    EXPECT_FALSE(it->eraser);
    EXPECT_EQ(it->x_raw, 1181);
    EXPECT_EQ(it->y_raw, 710);
    EXPECT_EQ(it->pressure_raw, 64);
    EXPECT_NEAR(it->pressure, 64.0f / 255.0f, 1e-6f);
    int tips = 0, out = 0, barrel2 = 0;
    for (const PenSample& s : samples) {
        tips += s.tip;
        out += !s.in_range;
        barrel2 += (s.buttons & kBarrel2) != 0;
        EXPECT_LE(s.x_raw, 3250);
        EXPECT_LE(s.y_raw, 2320);
    }
    EXPECT_EQ(tips, 22 + 16); // status 0x91 and 0x95
    EXPECT_EQ(out, 2 + 9);    // status 0x00 and 0x10
    EXPECT_EQ(barrel2, 105 + 16);
}

TEST(TabletDecode, UgeeV2ParameterStrings) {
    const char* rel = "hid/linux-kernel-uclogic/ugee_v2_string_descriptors.tsv";
    CAPRICCIO_REQUIRE_DATA(rel);
    const VendorProtocol* ugee = find_vendor_protocol("ugee-v2");
    ASSERT_NE(ugee, nullptr);
    EXPECT_EQ(find_vendor_protocol(0x28BD, 0x0935), ugee); // XP-Pen Deco L
    EXPECT_EQ(ugee->init_report.at(1), 0xB0);
    std::istringstream lines(read_file_text(data_root / rel));
    std::string line;
    int rows = 0;
    while (std::getline(lines, line)) {
        if (line.empty() || line[0] == '#' || line.starts_with("device"))
            continue;
        std::vector<std::string> cols;
        std::istringstream cells(line);
        for (std::string c; std::getline(cells, c, '\t');)
            cols.push_back(c);
        ASSERT_GE(cols.size(), 8u) << line;
        const auto bytes = read_hex_descriptors(cols[1]).at(0);
        const VendorParameters p = parse_parameters(ugee->parameters.at(0), bytes);
        EXPECT_EQ(p.x_max, std::stoll(cols[2])) << cols[0];
        EXPECT_EQ(p.y_max, std::stoll(cols[4])) << cols[0];
        EXPECT_EQ(p.pressure_max, std::stoll(cols[6])) << cols[0];
        EXPECT_EQ(p.buttons, std::stoi(cols[7])) << cols[0];
        const PenDecoder d = vendor_decoder(*ugee, p);
        if (std::stoll(cols[3]) == 0) {
            // The kernel's case of a zero resolution: the physical size is unknown.
            EXPECT_EQ(p.resolution_lpi, 0);
            EXPECT_EQ(d.capabilities().width_mm, 0.0);
        } else {
            EXPECT_EQ(p.resolution_lpi, 5080);
            // Physical size in 0.001 in, as the kernel computes it.
            EXPECT_EQ(d.layouts()[0].field(PenUsage::X).physical_max, std::stoll(cols[3]))
                << cols[0];
            EXPECT_EQ(d.layouts()[0].field(PenUsage::Y).physical_max, std::stoll(cols[5]))
                << cols[0];
        }
        ++rows;
    }
    EXPECT_EQ(rows, 4);
    // Too short a string is refused with a clear error.
    const std::vector<std::uint8_t> short_string{0x06, 0x03, 0x70, 0xb2, 0x10, 0x77};
    EXPECT_THROW(parse_parameters(ugee->parameters.at(0), short_string), FormatError);
}

TEST(TabletDecode, WaltopBigEndianPressureIsCorrectedByItsQuirk) {
    CAPRICCIO_REQUIRE_DATA("hid/digimend-tablets/Waltop_PID_0052/dumps/pen_pressure.txt");
    const auto dir = data_root / "hid/digimend-tablets/Waltop_PID_0052";
    // As declared, the pressure goes far past its maximum of 1023.
    const Ranges lied = ranges_of(
        decode_all(descriptor_decoder(dir / "rd/original.txt"), dir / "dumps/pen_pressure.txt"));
    EXPECT_EQ(lied.p_max, 65283);
    const auto samples = decode_all(descriptor_decoder(dir / "rd/original.txt", 0x172F, 0x0052),
                                    dir / "dumps/pen_pressure.txt");
    const Ranges fixed = ranges_of(samples);
    EXPECT_EQ(fixed.p_max, 1023);
    // Read big-endian, hovering is near zero and the pressure moves smoothly as the pen
    // presses; read as declared, every change of the low byte is a jump of 256 or more.
    const auto as_declared =
        decode_all(descriptor_decoder(dir / "rd/original.txt"), dir / "dumps/pen_pressure.txt");
    ASSERT_EQ(as_declared.size(), samples.size());
    int big_steps = 0, big_steps_declared = 0;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        EXPECT_LE(samples[i].pressure, 1.0f);
        if (!samples[i].tip) {
            EXPECT_LT(samples[i].pressure_raw, 16);
        }
        if (i > 0 && samples[i].tip && samples[i - 1].tip) { // within one touch
            big_steps += std::abs(samples[i].pressure_raw - samples[i - 1].pressure_raw) >= 256;
            big_steps_declared +=
                std::abs(as_declared[i].pressure_raw - as_declared[i - 1].pressure_raw) >= 256;
        }
    }
    EXPECT_GT(big_steps_declared, 100);
    EXPECT_LT(big_steps * 20, big_steps_declared);
}

TEST(TabletDecode, QuirkTableEntriesAreDistinctDevices) {
    const auto table = quirk_table();
    for (std::size_t i = 0; i < table.size(); ++i) {
        EXPECT_FALSE(table[i].why.empty());
        for (std::size_t j = i + 1; j < table.size(); ++j)
            EXPECT_FALSE(table[i].vid == table[j].vid && table[i].pid == table[j].pid);
    }
    EXPECT_EQ(quirks_for(0x256C, 0x006D).tilt_degrees, 60.0f);
    EXPECT_EQ(quirks_for(0x1234, 0x5678).tilt_degrees, 0.0f);
}

TEST(TabletDecode, SideButtonsReportedAsInvertMoveToTheSecondBarrel) {
    // A synthetic layout: tip bit 0, invert bit 1 of byte 1, X/Y bytes 2..5.
    PenReportLayout l{.report_id = 3, .size_bytes = 6};
    auto bit = [](std::uint32_t at) {
        PenField f;
        f.pieces[0] = {.offset = at, .size = 1};
        f.piece_count = 1;
        f.logical_max = 1;
        return f;
    };
    auto word = [](std::uint32_t at) {
        PenField f;
        f.pieces[0] = {.offset = at, .size = 16};
        f.piece_count = 1;
        f.logical_max = 1000;
        return f;
    };
    l.field(PenUsage::TipSwitch) = bit(8);
    l.field(PenUsage::Invert) = bit(9);
    l.field(PenUsage::X) = word(16);
    l.field(PenUsage::Y) = word(32);
    const std::vector<std::uint8_t> r{0x03, 0x02, 0xF4, 0x01, 0xE8, 0x03};
    const auto plain = PenDecoder({l}).decode(r, 0);
    ASSERT_TRUE(plain);
    EXPECT_TRUE(plain->eraser);
    EXPECT_EQ(plain->buttons, 0u);
    EXPECT_DOUBLE_EQ(plain->x, 0.5);
    EXPECT_DOUBLE_EQ(plain->y, 1.0);
    const auto fixed = PenDecoder({l}, {.invert_is_barrel = true}).decode(r, 0);
    ASSERT_TRUE(fixed);
    EXPECT_FALSE(fixed->eraser);
    EXPECT_EQ(fixed->buttons, kBarrel2);
}

} // namespace
} // namespace capriccio::tablet
