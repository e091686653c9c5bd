// The HID report descriptor parser on real descriptors read from tablets (../shared/data/hid):
// each gives the fields, bit positions and ranges its bytes declare.
#include "capriccio/tablet/hid_descriptor.h"

#include "tablet_test_support.h"
#include "test_support.h"

#include <gtest/gtest.h>

namespace capriccio::tablet {
namespace {

using test::descriptors_of;

constexpr const char* kHid = "hid";

const PenField& field(const PenReportLayout& l, PenUsage u) {
    return l.field(u);
}

TEST(TabletDescriptor, HuionHs610FirmwareModeDeclaresAStandardPen) {
    CAPRICCIO_REQUIRE_DATA("hid/digimend-tablets/Huion_HS610/rd/original1.txt");
    const auto ds =
        descriptors_of(data_root / kHid / "digimend-tablets/Huion_HS610/rd/original1.txt");
    ASSERT_EQ(ds.size(), 1u);
    EXPECT_EQ(ds[0].size(), 93u);
    const ReportDescriptor d = parse_report_descriptor(ds[0]);
    ASSERT_EQ(d.pen_reports.size(), 1u);
    const PenReportLayout& pen = d.pen_reports[0];
    EXPECT_EQ(pen.report_id, 10);
    EXPECT_EQ(pen.size_bytes, 10u);
    // Byte 1: tip, barrel, eraser, invert in bits 0..3; In Range at bit 6 (after the id byte).
    EXPECT_EQ(field(pen, PenUsage::TipSwitch).pieces[0].offset, 8u);
    EXPECT_EQ(field(pen, PenUsage::Barrel1).pieces[0].offset, 9u);
    EXPECT_EQ(field(pen, PenUsage::Eraser).pieces[0].offset, 10u);
    EXPECT_EQ(field(pen, PenUsage::Invert).pieces[0].offset, 11u);
    EXPECT_EQ(field(pen, PenUsage::InRange).pieces[0].offset, 14u);
    EXPECT_EQ(field(pen, PenUsage::X).pieces[0].offset, 16u);
    EXPECT_EQ(field(pen, PenUsage::X).pieces[0].size, 16);
    EXPECT_EQ(field(pen, PenUsage::X).logical_max, 32767);
    EXPECT_EQ(field(pen, PenUsage::Y).pieces[0].offset, 32u);
    EXPECT_EQ(field(pen, PenUsage::TipPressure).pieces[0].offset, 48u);
    EXPECT_EQ(field(pen, PenUsage::TipPressure).logical_max, 8191);
    EXPECT_EQ(field(pen, PenUsage::XTilt).pieces[0].offset, 64u);
    EXPECT_TRUE(field(pen, PenUsage::XTilt).is_signed);
    EXPECT_EQ(field(pen, PenUsage::XTilt).logical_min, -127);
    EXPECT_EQ(field(pen, PenUsage::YTilt).logical_max, 127);
    EXPECT_EQ(field(pen, PenUsage::X).unit_exponent, -3);

    // The linuxwacom capture of the same tablet is byte-identical and parses the same.
    const auto other = data_root / kHid /
                       "linuxwacom-wacom-hid-descriptors/Huion HS610/sysinfo.1lDtKRKov2/"
                       "0003:256C:006D.000F.hid.bin";
    if (std::filesystem::exists(other)) {
        EXPECT_EQ(descriptors_of(other).at(0), ds[0]);
    }
}

TEST(TabletDescriptor, HuionHs610VendorInterfaceHasNoPenUsages) {
    CAPRICCIO_REQUIRE_DATA("hid/digimend-tablets/Huion_HS610/rd/original0.txt");
    const auto ds =
        descriptors_of(data_root / kHid / "digimend-tablets/Huion_HS610/rd/original0.txt");
    ASSERT_FALSE(ds.empty());
    const ReportDescriptor d = parse_report_descriptor(ds[0]);
    EXPECT_TRUE(d.pen_reports.empty());
    EXPECT_TRUE(d.vendor_only());
}

TEST(TabletDescriptor, PressureInsideAMouseCollectionIsFoundByUsage) {
    CAPRICCIO_REQUIRE_DATA("hid/digimend-tablets/XP-Pen_Star_06/rd/original0.txt");
    const auto ds =
        descriptors_of(data_root / kHid / "digimend-tablets/XP-Pen_Star_06/rd/original0.txt");
    ASSERT_EQ(ds.size(), 1u);
    const ReportDescriptor d = parse_report_descriptor(ds[0]);
    // Report 8 is a relative mouse (not a pen); report 9 is an absolute "mouse" with pressure.
    ASSERT_EQ(d.pen_reports.size(), 1u);
    const PenReportLayout& pen = d.pen_reports[0];
    EXPECT_EQ(pen.report_id, 9);
    EXPECT_EQ(d.applications.at(0), 0x00010002u); // Generic Desktop / Mouse
    EXPECT_EQ(field(pen, PenUsage::TipPressure).logical_max, 8191);
    EXPECT_EQ(field(pen, PenUsage::TipPressure).pieces[0].offset, 48u);
    EXPECT_EQ(field(pen, PenUsage::X).logical_max, 32767);
    // Buttons 1..3 stand in for tip and side buttons.
    EXPECT_EQ(field(pen, PenUsage::TipSwitch).pieces[0].offset, 8u);
    EXPECT_EQ(field(pen, PenUsage::Barrel1).pieces[0].offset, 9u);
    EXPECT_EQ(field(pen, PenUsage::Barrel2).pieces[0].offset, 10u);
}

TEST(TabletDescriptor, FourByteLogicalMaximumAndPushPop) {
    CAPRICCIO_REQUIRE_DATA("hid/digimend-tablets/XP-Pen_Star_06/rd/original1.txt");
    const auto ds =
        descriptors_of(data_root / kHid / "digimend-tablets/XP-Pen_Star_06/rd/original1.txt");
    ASSERT_EQ(ds.size(), 1u);
    const ReportDescriptor d = parse_report_descriptor(ds[0]);
    const PenReportLayout* pen = d.pen_report(7);
    ASSERT_NE(pen, nullptr);
    EXPECT_EQ(field(*pen, PenUsage::X).logical_max, 50800); // 27 70 C6 00 00
    EXPECT_EQ(field(*pen, PenUsage::Y).logical_max, 30480);
    // X and Y were declared inside Push/Pop with units of inches: pressure after Pop has none.
    EXPECT_EQ(field(*pen, PenUsage::X).unit, 0x13u);
    EXPECT_EQ(field(*pen, PenUsage::TipPressure).unit, 0u);
    EXPECT_EQ(field(*pen, PenUsage::TipPressure).logical_max, 8191);
    EXPECT_NEAR(field_length_mm(field(*pen, PenUsage::X)), 0.820 * 25.4, 1e-9);
    EXPECT_EQ(field(*pen, PenUsage::InRange).pieces[0].offset, 8u + 5u);
}

TEST(TabletDescriptor, ThirteenBitPressureIsBitPacked) {
    const char* rel = "hid/linuxwacom-wacom-hid-descriptors/XP-Pen Deco Mini 4/sysinfo.ixRe9fapJd/"
                      "0003:28BD:0929.0009.hid.bin";
    CAPRICCIO_REQUIRE_DATA(rel);
    const ReportDescriptor d = parse_report_descriptor(descriptors_of(data_root / rel).at(0));
    const PenReportLayout* pen = d.pen_report(7);
    ASSERT_NE(pen, nullptr);
    const PenField& p = field(*pen, PenUsage::TipPressure);
    EXPECT_EQ(p.pieces[0].size, 13);
    EXPECT_EQ(p.pieces[0].offset, 48u);
    EXPECT_EQ(p.logical_max, 8191);
    EXPECT_EQ(field(*pen, PenUsage::X).logical_max, 20320);
    EXPECT_EQ(field(*pen, PenUsage::Y).logical_max, 15240);
    EXPECT_EQ(pen->size_bytes, 1u + 1u + 2u + 2u + 4u); // 13 + 19 bits of padding
}

TEST(TabletDescriptor, WacomVendorPageMirrorsDigitizerUsages) {
    const char* rel = "hid/linuxwacom-wacom-hid-descriptors/Wacom Intuos S (3rd-gen)/"
                      "sysinfo.SnJcZT74MO/0003:056A:0374.000A.hid.bin";
    CAPRICCIO_REQUIRE_DATA(rel);
    const ReportDescriptor d = parse_report_descriptor(descriptors_of(data_root / rel).at(0));
    // Only FF0D usages: the alias finds report 16 with X 15200, Y 9500, pressure 4095.
    const PenReportLayout* pen = d.pen_report(16);
    ASSERT_NE(pen, nullptr);
    EXPECT_EQ(field(*pen, PenUsage::X).logical_max, 15200);
    EXPECT_EQ(field(*pen, PenUsage::Y).logical_max, 9500);
    EXPECT_EQ(field(*pen, PenUsage::TipPressure).logical_max, 4095);
    for (std::uint32_t a : d.applications)
        EXPECT_EQ(a >> 16, 0xFF0Du);
}

TEST(TabletDescriptor, PenPartnerHidesItsPenBehindVendorFields) {
    const char* rel = "hid/linuxwacom-wacom-hid-descriptors/Wacom PenPartner/hidrecord.txt";
    CAPRICCIO_REQUIRE_DATA(rel);
    const auto ds = descriptors_of(data_root / rel);
    ASSERT_EQ(ds.size(), 1u);
    EXPECT_EQ(ds[0].size(), 110u);
    const ReportDescriptor d = parse_report_descriptor(ds[0]);
    EXPECT_TRUE(d.pen_reports.empty()); // report 1 is a relative mouse, report 2 vendor bytes
    ASSERT_EQ(d.input_reports.size(), 3u);
    EXPECT_EQ(d.input_reports[1].report_id, 2);
    EXPECT_EQ(d.input_reports[1].size_bytes, 8u);
}

/// Every real descriptor in the data parses (the multi-interface files give each of theirs).
TEST(TabletDescriptor, EveryRecordedDescriptorParses) {
    CAPRICCIO_REQUIRE_DATA("hid");
    int files = 0, descriptors = 0, with_pen = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(data_root / kHid)) {
        const std::string name = e.path().filename().string();
        const bool bin = name.ends_with(".hid.bin");
        const bool txt = name.starts_with("original") && name.ends_with(".txt");
        if (!e.is_regular_file() || !(bin || txt))
            continue;
        ++files;
        for (const auto& bytes : descriptors_of(e.path())) {
            ++descriptors;
            ReportDescriptor d;
            ASSERT_NO_THROW(d = parse_report_descriptor(bytes)) << e.path();
            with_pen += !d.pen_reports.empty();
            for (const PenReportLayout& pen : d.pen_reports) {
                EXPECT_GT(pen.field(PenUsage::X).logical_max, 0) << e.path();
                for (const PenField& f : pen.fields)
                    EXPECT_LE(f.end_bit(), pen.size_bytes * 8) << e.path();
            }
        }
    }
    EXPECT_GT(files, 300);
    EXPECT_GT(with_pen, 150);
    std::cout << files << " files, " << descriptors << " descriptors, " << with_pen
              << " with a pen\n";
}

} // namespace
} // namespace capriccio::tablet
