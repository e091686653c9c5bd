// `capriccio tablets`: the pen tablets plugged in, what they can do, and their samples live;
// `capriccio tablets --decode DESCRIPTOR [REPORTS]`: the same decoding offline, from files.
#include "commands.h"

#include "capriccio/tablet/hex_records.h"
#include "capriccio/tablet/hid_descriptor.h"
#include "capriccio/tablet/pen_decoder.h"
#include "capriccio/tablet/tablet_service.h"
#include "capriccio/tablet/usb_tablets.h"
#include "capriccio/tablet/vendor_protocols.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace capriccio::cli {
namespace {

using namespace capriccio::tablet;

struct TabletsFlags {
    std::string decode;
    std::string reports;
    std::string vid, pid;
    std::string strings;
    std::string vendor;
    int interface = -1;
    bool stream = false;
    double seconds = 0;
};

std::string read_all(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw FileError(path, "cannot open");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::uint16_t hex_id(const std::string& text, const char* flag) {
    try {
        std::size_t used = 0;
        const unsigned long v = std::stoul(text, &used, 16);
        if (used == text.size() && v <= 0xFFFF)
            return std::uint16_t(v);
    } catch (const std::exception&) {
    }
    throw ParameterError(fmt::format("tablets: {} '{}' is not a 16-bit hex id", flag, text));
}

nlohmann::json field_json(const PenField& f) {
    nlohmann::json bits = nlohmann::json::array();
    for (std::size_t i = 0; i < f.piece_count; ++i)
        bits.push_back({{"offset", f.pieces[i].offset}, {"size", f.pieces[i].size}});
    return {{"bits", bits},         {"signed", f.is_signed}, {"min", f.logical_min},
            {"max", f.logical_max}, {"unit", f.unit},        {"unit_exponent", f.unit_exponent}};
}

nlohmann::json layout_json(const PenReportLayout& l) {
    nlohmann::json fields = nlohmann::json::object();
    for (std::size_t u = 0; u < kPenUsageCount; ++u)
        if (l.fields[u].present())
            fields[std::string(pen_usage_name(PenUsage(u)))] = field_json(l.fields[u]);
    return {{"report_id", l.report_id}, {"size", l.size_bytes}, {"fields", fields}};
}

nlohmann::json capabilities_json(const PenCapabilities& c) {
    return {{"x_max", c.x_max},       {"y_max", c.y_max},         {"pressure_max", c.pressure_max},
            {"width_mm", c.width_mm}, {"height_mm", c.height_mm}, {"tilt", c.tilt},
            {"twist", c.twist},       {"eraser", c.eraser},       {"buttons", c.buttons}};
}

nlohmann::json sample_json(const PenSample& s) {
    nlohmann::json j{{"report_id", s.report_id},
                     {"x_raw", s.x_raw},
                     {"y_raw", s.y_raw},
                     {"x", s.x},
                     {"y", s.y},
                     {"pressure_raw", s.pressure_raw},
                     {"pressure", s.pressure},
                     {"tilt_x", s.tilt_x},
                     {"tilt_y", s.tilt_y},
                     {"twist", s.twist},
                     {"tip", s.tip},
                     {"in_range", s.in_range},
                     {"eraser", s.eraser},
                     {"buttons", s.buttons}};
    j["t"] = s.time;
    if (s.unplugged)
        j["unplugged"] = true;
    return j;
}

/// The string descriptor holding `block`: from a probe.txt, or the file as one hex string.
std::optional<std::vector<std::uint8_t>> parameter_string(const std::string& path,
                                                          const ParameterBlock& block) {
    const std::string text = read_all(path);
    const auto strings = read_string_descriptors(text);
    if (auto it = strings.find(block.string_index); it != strings.end())
        return it->second;
    if (!strings.empty())
        return std::nullopt;
    const auto all = read_hex_descriptors(text, path);
    if (!all.empty())
        return all.front();
    return std::nullopt;
}

PenDecoder vendor_decoder_from_flags(const VendorProtocol& p, std::uint16_t pid,
                                     const TabletsFlags& flags, std::uint16_t vid) {
    if (!p.parameters.empty()) {
        if (flags.strings.empty())
            throw ParameterError(fmt::format(
                "tablets: the {} protocol reads its maxima from string descriptor {}: give "
                "--strings (a probe.txt or the descriptor's hex bytes)",
                p.name, p.parameters.front().string_index));
        for (const ParameterBlock& block : p.parameters)
            if (auto s = parameter_string(flags.strings, block))
                return vendor_decoder(p, parse_parameters(block, *s), quirks_for(vid, pid));
        throw FormatError(flags.strings, "no string descriptor the protocol reads");
    }
    const auto fixed = fixed_parameters(p, pid);
    if (!fixed)
        throw ParameterError(fmt::format(
            "tablets: the {} protocol knows no maxima for product {:04x}", p.name, pid));
    return vendor_decoder(p, *fixed, quirks_for(vid, pid));
}

void run_decode(const TabletsFlags& flags) {
    const std::uint16_t vid = flags.vid.empty() ? 0 : hex_id(flags.vid, "--vid");
    const std::uint16_t pid = flags.pid.empty() ? 0 : hex_id(flags.pid, "--pid");
    std::vector<PenReportLayout> layouts;
    for (const auto& bytes : read_descriptor_file_contents(read_all(flags.decode), flags.decode)) {
        const ReportDescriptor d = parse_report_descriptor(bytes);
        for (const PenReportLayout& l : d.pen_reports)
            if (std::none_of(layouts.begin(), layouts.end(),
                             [&](const PenReportLayout& o) { return o.report_id == l.report_id; }))
                layouts.push_back(l);
    }
    const VendorProtocol* vendor =
        !flags.vendor.empty() ? find_vendor_protocol(flags.vendor) : find_vendor_protocol(vid, pid);
    if (!flags.vendor.empty() && !vendor)
        throw ParameterError("tablets: unknown --vendor '" + flags.vendor + "'");
    PenDecoder decoder;
    std::string protocol = "hid";
    if (vendor && (layouts.empty() || !flags.vendor.empty())) {
        decoder = vendor_decoder_from_flags(*vendor, pid, flags, vid);
        protocol = std::string(vendor->name);
    } else {
        if (layouts.empty())
            throw FormatError(flags.decode,
                              "the descriptor declares no pen report (a vendor protocol needs "
                              "--vid and --pid, or --vendor)");
        decoder = PenDecoder(std::move(layouts), quirks_for(vid, pid));
    }
    if (flags.reports.empty()) {
        nlohmann::json reports = nlohmann::json::array();
        for (const PenReportLayout& l : decoder.layouts())
            reports.push_back(layout_json(l));
        std::cout << nlohmann::json{{"protocol", protocol},
                                    {"capabilities", capabilities_json(decoder.capabilities())},
                                    {"pen_reports", reports}}
                         .dump()
                  << '\n';
        return;
    }
    int index = 0;
    for (const HexRecord& r : read_hex_records(read_all(flags.reports), flags.reports)) {
        const double t = r.time.value_or(double(index++));
        if (flags.interface >= 0 && r.interface >= 0 && r.interface != flags.interface)
            continue;
        if (auto s = decoder.decode(r.bytes, t))
            std::cout << sample_json(*s).dump() << '\n';
    }
}

std::atomic<bool> g_interrupted{false};

void run_live(const TabletsFlags& flags) {
    std::string error;
    std::unique_ptr<TabletBus> bus = open_usb_bus(error);
    if (!bus) {
        std::cout << "No tablets: " << error << '\n';
        return;
    }
    const std::vector<TabletDeviceInfo> found = bus->scan();
    if (found.empty())
        std::cout << "No pen tablet found. If one is plugged in, install " << kUdevRulePath
                  << " into /etc/udev/rules.d/ and replug it.\n";
    for (const TabletDeviceInfo& d : found)
        std::cout << fmt::format("{}  {:04x}:{:04x}  interface {}  protocol {}  ({})\n", d.name,
                                 d.vid, d.pid, d.interface, d.protocol, d.id());
    if (!flags.stream) {
        // Capabilities need the device opened (and its kernel driver detached for a moment).
        for (const TabletDeviceInfo& d : found) {
            try {
                OpenedTablet t = bus->open(d);
                std::cout << "  " << capabilities_json(t.decoder.capabilities()).dump() << '\n';
            } catch (const TabletOpenError& e) {
                std::cout << "  not opened: " << e.what()
                          << (e.reason() == TabletOpenError::Reason::PermissionDenied
                                  ? fmt::format(" (install {})", kUdevRulePath)
                                  : std::string())
                          << '\n';
            }
        }
        return;
    }
    TabletService service(std::move(bus));
    service.start();
    std::signal(SIGINT, [](int) { g_interrupted = true; });
    const auto start = std::chrono::steady_clock::now();
    while (!g_interrupted &&
           (flags.seconds <= 0 ||
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
                flags.seconds)) {
        while (auto m = service.take_message())
            std::cerr << *m << '\n';
        for (const TabletSample& s : service.take_samples()) {
            nlohmann::json j = sample_json(s.sample);
            j["device"] = s.device;
            std::cout << j.dump() << '\n';
        }
        std::cout.flush();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    // The service's destructor stops the readers and gives the interfaces back to the kernel.
}

} // namespace

void add_tablets_command(CLI::App& app) {
    auto flags = std::make_shared<TabletsFlags>();
    CLI::App* cmd = app.add_subcommand(
        "tablets", "List pen tablets and stream their samples, or decode recorded reports");
    cmd->add_option("--decode", flags->decode,
                    "Decode offline: a HID report descriptor (raw bytes, or hex text such as "
                    "usbhid-dump or hid-recorder output)");
    cmd->add_option("reports", flags->reports,
                    "With --decode: recorded reports, hex one per line (optionally after a "
                    "timestamp), usbhid-dump or hid-recorder output");
    cmd->add_option("--vid", flags->vid,
                    "USB vendor id (hex): selects quirks and vendor protocols");
    cmd->add_option("--pid", flags->pid, "USB product id (hex)");
    cmd->add_option("--vendor", flags->vendor,
                    "Decode with this vendor protocol (huion-v2, ugee-v2, wacom-graphire)");
    cmd->add_option("--strings", flags->strings,
                    "The vendor parameter string descriptor: a probe.txt or hex bytes");
    cmd->add_option("--interface", flags->interface,
                    "Only reports recorded on this interface (usbhid-dump files)");
    cmd->add_flag("--stream", flags->stream, "Stream decoded samples as JSON lines (Ctrl-C ends)");
    cmd->add_option("--seconds", flags->seconds, "With --stream: stop after this long");
    cmd->callback([flags] {
        if (!flags->decode.empty())
            run_decode(*flags);
        else if (!flags->reports.empty())
            throw ParameterError("tablets: recorded reports need --decode DESCRIPTOR");
        else
            run_live(*flags);
    });
}

} // namespace capriccio::cli
