// `capriccio tablets --decode`: recorded descriptors and reports from ../shared/data/hid decoded
// offline into JSON lines, as a user diagnosing a tablet would run it.
#include "cli_test_support.h"
#include "test_support.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace capriccio::test {
namespace {

std::vector<nlohmann::json> json_lines(const std::string& out) {
    std::vector<nlohmann::json> lines;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);)
        if (!line.empty())
            lines.push_back(nlohmann::json::parse(line));
    return lines;
}

TEST(CliTablets, DecodesFirmwareModeReportsIntoJsonLines) {
    CAPRICCIO_REQUIRE_DATA("hid/digimend-tablets/Huion_HS610/dumps/default/pen_pressure.txt");
    const auto dir = data_root / "hid/digimend-tablets/Huion_HS610";
    const CliResult r = run_cli("tablets --decode " + quoted((dir / "rd/original1.txt").string()) +
                                " " + quoted((dir / "dumps/default/pen_pressure.txt").string()) +
                                " --vid 256c --pid 006d");
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto lines = json_lines(r.out);
    ASSERT_EQ(lines.size(), 1327u);
    const auto& first = lines.front();
    EXPECT_EQ(first["x_raw"], 0x3549);
    EXPECT_EQ(first["y_raw"], 0x3E41);
    EXPECT_NEAR(first["x"].get<double>(), 0x3549 / 32767.0, 1e-9);
    EXPECT_EQ(first["tilt_x"], -36.0);
    EXPECT_EQ(first["tip"], false);
    EXPECT_EQ(first["in_range"], true);
    EXPECT_NEAR(first["t"].get<double>(), 1556676434.013064, 1e-6);
    int full = 0;
    for (const auto& l : lines) {
        for (const char* key :
             {"x", "y", "pressure_raw", "pressure", "tilt_y", "twist", "eraser", "buttons"})
            EXPECT_TRUE(l.contains(key)) << key;
        full += l["pressure_raw"] == 8191 && l["pressure"] == 1.0;
    }
    EXPECT_GT(full, 0);
}

TEST(CliTablets, VendorModeNeedsAndUsesTheParameterString) {
    CAPRICCIO_REQUIRE_DATA("hid/digimend-tablets/Huion_HS610/probe.txt");
    const auto dir = data_root / "hid/digimend-tablets/Huion_HS610";
    const std::string base = "tablets --decode " + quoted((dir / "rd/original0.txt").string()) +
                             " " + quoted((dir / "dumps/enabled/pen_pressure.txt").string()) +
                             " --vid 256c --pid 006d";
    const CliResult missing = run_cli(base);
    EXPECT_NE(missing.exit_code, 0);
    EXPECT_NE(missing.out.find("--strings"), std::string::npos) << missing.out;
    const CliResult r = run_cli(base + " --strings " + quoted((dir / "probe.txt").string()));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto lines = json_lines(r.out);
    ASSERT_FALSE(lines.empty());
    std::int64_t p_max = 0;
    for (const auto& l : lines) {
        p_max = std::max<std::int64_t>(p_max, l["pressure_raw"].get<std::int64_t>());
        EXPECT_LE(l["x"].get<double>(), 1.0);
    }
    EXPECT_EQ(p_max, 8191);
}

TEST(CliTablets, DescriptorAloneListsThePenReports) {
    const auto dir = scratch_dir("cli-tablets");
    const auto rd = dir / "hs610.txt";
    std::ofstream(rd) << "05 0D 09 02 A1 01 85 0A 09 20 A1 00 09 42 09 44 09 45 09 3C 15 00 25 01 "
                         "75 01 95 06 81 02 09 32 75 01 95 01 81 02 81 03 05 01 09 30 09 31 55 0D "
                         "65 33 26 FF 7F 35 00 46 00 08 75 10 95 02 81 02 05 0D 09 30 26 FF 1F 75 "
                         "10 95 01 81 02 09 3D 09 3E 15 81 25 7F 75 08 95 02 81 02 C0 C0\n";
    const CliResult r = run_cli("tablets --decode " + quoted(rd.string()));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["protocol"], "hid");
    EXPECT_EQ(j["capabilities"]["pressure_max"], 8191);
    EXPECT_EQ(j["capabilities"]["tilt"], true);
    EXPECT_EQ(j["pen_reports"][0]["report_id"], 10);
    EXPECT_EQ(j["pen_reports"][0]["fields"]["tip_pressure"]["bits"][0]["offset"], 48);

    // Plain reports with timestamps, and a hostile descriptor gives one clear line.
    const auto reports = dir / "reports.txt";
    std::ofstream(reports) << "0.5 0A 81 FF 3F FF 3F FF 0F 00 00\n";
    const CliResult d =
        run_cli("tablets --decode " + quoted(rd.string()) + " " + quoted(reports.string()));
    ASSERT_EQ(d.exit_code, 0) << d.out;
    const auto s = nlohmann::json::parse(d.out);
    EXPECT_EQ(s["t"], 0.5);
    EXPECT_EQ(s["tip"], true);
    EXPECT_EQ(s["pressure_raw"], 0x0FFF);
    const auto bad = dir / "bad.txt";
    std::ofstream(bad) << "05 0D A1 01 27 FF\n";
    const CliResult e = run_cli("tablets --decode " + quoted(bad.string()));
    EXPECT_NE(e.exit_code, 0);
    EXPECT_NE(e.out.find("report descriptor"), std::string::npos) << e.out;
    std::filesystem::remove_all(dir);
}

} // namespace
} // namespace capriccio::test
