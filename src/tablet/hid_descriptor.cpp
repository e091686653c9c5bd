#include "capriccio/tablet/hid_descriptor.h"

#include "capriccio/core/error.h"

#include <algorithm>
#include <map>
#include <optional>
#include <string>

namespace capriccio::tablet {

std::string_view pen_usage_name(PenUsage usage) noexcept {
    static constexpr std::array<std::string_view, kPenUsageCount> names{
        "x",       "y",      "tip_pressure", "tip_switch",    "in_range", "barrel1", "barrel2",
        "barrel3", "invert", "eraser",       "secondary_tip", "x_tilt",   "y_tilt",  "twist"};
    return names[std::size_t(usage)];
}

std::uint32_t PenField::bit_count() const noexcept {
    std::uint32_t n = 0;
    for (std::size_t i = 0; i < piece_count; ++i)
        n += pieces[i].size;
    return n;
}

std::uint32_t PenField::end_bit() const noexcept {
    std::uint32_t end = 0;
    for (std::size_t i = 0; i < piece_count; ++i)
        end = std::max(end, pieces[i].offset + pieces[i].size);
    return end;
}

const PenReportLayout* ReportDescriptor::pen_report(std::uint8_t report_id) const noexcept {
    for (const PenReportLayout& r : pen_reports)
        if (r.report_id == report_id)
            return &r;
    return nullptr;
}

bool ReportDescriptor::vendor_only() const noexcept {
    return pen_reports.empty() && std::any_of(applications.begin(), applications.end(),
                                              [](std::uint32_t a) { return a >> 16 >= 0xFF00; });
}

namespace {

constexpr std::uint16_t kGenericDesktop = 0x01;
constexpr std::uint16_t kButtonPage = 0x09;
constexpr std::uint16_t kDigitizer = 0x0D;
constexpr std::uint16_t kWacomVendor = 0xFF0D;
constexpr std::size_t kMaxDepth = 64;
constexpr std::size_t kMaxPush = 16;
constexpr std::size_t kMaxUsages = 1024;

struct Globals {
    std::uint16_t usage_page = 0;
    std::int64_t logical_min = 0;
    std::int64_t logical_max_signed = 0;
    std::int64_t logical_max_unsigned = 0;
    std::int64_t physical_min = 0;
    std::int64_t physical_max = 0;
    bool physical_set = false;
    std::int8_t unit_exponent = 0;
    std::uint32_t unit = 0;
    std::uint32_t report_size = 0;
    std::uint32_t report_count = 0;
    std::uint8_t report_id = 0;
};

/// A range of usages (a single usage is first == last), full 32-bit page << 16 | id.
struct UsageRange {
    std::uint32_t first = 0, last = 0;
};

/// The Wacom alias: FF0D:00uu is Digitizer uu, FF0D:01uu Generic Desktop uu.
std::uint32_t canonical_usage(std::uint32_t usage) noexcept {
    if (usage >> 16 != kWacomVendor)
        return usage;
    const std::uint32_t id = usage & 0xFFFF;
    if (id >> 8 == 0x00)
        return std::uint32_t(kDigitizer) << 16 | id;
    if (id >> 8 == 0x01)
        return std::uint32_t(kGenericDesktop) << 16 | (id & 0xFF);
    return usage;
}

/// The pen usage of a HID usage, or nullopt. Buttons 1..3 come back as Tip/Barrel1/Barrel2 and
/// are marked, so that real Digitizer switches win over them.
std::optional<PenUsage> pen_usage_of(std::uint32_t usage, bool& from_button) noexcept {
    from_button = false;
    const std::uint32_t u = canonical_usage(usage);
    const std::uint32_t page = u >> 16, id = u & 0xFFFF;
    if (page == kGenericDesktop) {
        if (id == 0x30)
            return PenUsage::X;
        if (id == 0x31)
            return PenUsage::Y;
    } else if (page == kDigitizer) {
        switch (id) {
        case 0x30:
            return PenUsage::TipPressure;
        case 0x32:
            return PenUsage::InRange;
        case 0x3C:
            return PenUsage::Invert;
        case 0x3D:
            return PenUsage::XTilt;
        case 0x3E:
            return PenUsage::YTilt;
        case 0x41:
            return PenUsage::Twist;
        case 0x42:
            return PenUsage::TipSwitch;
        case 0x43:
            return PenUsage::SecondaryTip;
        case 0x44:
            return PenUsage::Barrel1;
        case 0x45:
            return PenUsage::Eraser;
        case 0x46:
            return PenUsage::Barrel2; // "Tablet Pick": UC-Logic's second side button
        case 0x5A:
            return PenUsage::Barrel2; // Secondary Barrel Switch
        default:
            break;
        }
    } else if (page == kButtonPage && id >= 1 && id <= 3) {
        from_button = true;
        return id == 1 ? PenUsage::TipSwitch : id == 2 ? PenUsage::Barrel1 : PenUsage::Barrel2;
    }
    return std::nullopt;
}

/// Fields of one input report while it is being declared.
struct ReportBuild {
    std::uint32_t bits = 0;
    std::uint32_t application = 0;
    PenReportLayout layout;
    std::array<PenField, kPenUsageCount> from_buttons{};
};

class Parser {
public:
    explicit Parser(std::span<const std::uint8_t> bytes) : m_bytes(bytes) {}

    ReportDescriptor run() {
        std::size_t pos = 0;
        while (pos < m_bytes.size()) {
            m_item_offset = pos;
            const std::uint8_t prefix = m_bytes[pos];
            if (prefix == 0xFE) { // long item: size, tag, data; nothing a pen needs
                if (m_bytes.size() - pos < 3)
                    fail("truncated long item");
                const std::size_t size = m_bytes[pos + 1];
                if (m_bytes.size() - pos - 3 < size)
                    fail("truncated long item");
                pos += 3 + size;
                continue;
            }
            static constexpr std::size_t sizes[] = {0, 1, 2, 4};
            const std::size_t size = sizes[prefix & 0x3];
            if (m_bytes.size() - pos - 1 < size)
                fail("truncated item");
            std::uint32_t udata = 0;
            for (std::size_t i = 0; i < size; ++i)
                udata |= std::uint32_t(m_bytes[pos + 1 + i]) << (8 * i);
            std::int64_t sdata = udata;
            if (size > 0 && size < 4 && (udata >> (8 * size - 1)) & 1)
                sdata = std::int64_t(udata) - (std::int64_t(1) << (8 * size));
            else if (size == 4)
                sdata = std::int32_t(udata);
            item((prefix >> 2) & 0x3, prefix >> 4, size, udata, sdata);
            pos += 1 + size;
        }
        if (m_depth != 0)
            fail("collection not closed at the end");
        return finish();
    }

private:
    [[noreturn]] void fail(const std::string& what) const {
        throw FormatError("report descriptor", what + " at byte " + std::to_string(m_item_offset));
    }

    void item(int type, int tag, std::size_t size, std::uint32_t udata, std::int64_t sdata) {
        switch (type) {
        case 0:
            main_item(tag, udata);
            break;
        case 1:
            global_item(tag, size, udata, sdata);
            break;
        case 2:
            local_item(tag, size, udata);
            break;
        default:
            break; // reserved
        }
    }

    void global_item(int tag, std::size_t size, std::uint32_t udata, std::int64_t sdata) {
        Globals& g = m_globals;
        switch (tag) {
        case 0x0:
            g.usage_page = std::uint16_t(udata);
            break;
        case 0x1:
            g.logical_min = sdata;
            break;
        case 0x2:
            g.logical_max_signed = sdata;
            g.logical_max_unsigned = udata;
            break;
        case 0x3:
            g.physical_min = sdata;
            g.physical_set = true;
            break;
        case 0x4:
            g.physical_max = sdata;
            g.physical_set = true;
            break;
        case 0x5: // unit exponent: a 4-bit signed nibble in practice, else signed data
            g.unit_exponent =
                std::int8_t(size == 1 && udata <= 0xF ? (udata >= 8 ? int(udata) - 16 : int(udata))
                                                      : std::clamp<std::int64_t>(sdata, -16, 15));
            break;
        case 0x6:
            g.unit = udata;
            break;
        case 0x7:
            if (udata > 255)
                fail("report size above 255 bits");
            g.report_size = udata;
            break;
        case 0x8:
            if (udata == 0 || udata > 255)
                fail("report id outside 1..255");
            g.report_id = std::uint8_t(udata);
            m_uses_ids = true;
            break;
        case 0x9:
            if (udata > kMaxReportBytes * 8)
                fail("report count too large");
            g.report_count = udata;
            break;
        case 0xA:
            if (m_stack.size() >= kMaxPush)
                fail("Push nested too deep");
            m_stack.push_back(g);
            break;
        case 0xB:
            if (m_stack.empty())
                fail("Pop without Push");
            g = m_stack.back();
            m_stack.pop_back();
            break;
        default:
            break;
        }
    }

    void local_item(int tag, std::size_t size, std::uint32_t udata) {
        // A 4-byte usage names its own page; a shorter one takes the current page.
        const std::uint32_t usage =
            size == 4 ? udata : (std::uint32_t(m_globals.usage_page) << 16 | (udata & 0xFFFF));
        switch (tag) {
        case 0x0:
            if (m_usages.size() < kMaxUsages)
                m_usages.push_back({usage, usage});
            break;
        case 0x1:
            m_usage_min = usage;
            break;
        case 0x2:
            if (m_usage_min && m_usages.size() < kMaxUsages) {
                const std::uint32_t lo = *m_usage_min;
                m_usages.push_back({lo, std::max(lo, usage)});
            }
            m_usage_min.reset();
            break;
        default:
            break; // designators, strings, delimiters
        }
    }

    void main_item(int tag, std::uint32_t udata) {
        switch (tag) {
        case 0x8:
            input(udata);
            break;
        case 0x9:   // output
        case 0xB: { // feature: they advance their own reports, not input ones
            break;
        }
        case 0xA:
            collection(udata);
            break;
        case 0xC:
            if (m_depth == 0)
                fail("End Collection without Collection");
            --m_depth;
            if (m_depth == 0)
                m_application = 0;
            break;
        default:
            break;
        }
        m_usages.clear();
        m_usage_min.reset();
    }

    void collection(std::uint32_t type) {
        if (m_depth >= kMaxDepth)
            fail("collections nested too deep");
        const std::uint32_t usage = m_usages.empty() ? 0 : m_usages.front().first;
        if (m_depth == 0 && (type == 0x01 || type == 0x00)) {
            m_application = usage;
            m_applications.push_back(usage);
        }
        ++m_depth;
    }

    /// The i-th usage of the current main item (the last one repeats), or 0.
    std::uint32_t usage_at(std::uint32_t i) const noexcept {
        if (m_usages.empty())
            return 0;
        std::uint64_t index = i;
        for (const UsageRange& r : m_usages) {
            const std::uint64_t n = std::uint64_t(r.last) - r.first + 1;
            if (index < n)
                return r.first + std::uint32_t(index);
            index -= n;
        }
        return m_usages.back().last;
    }

    void input(std::uint32_t flags) {
        const Globals& g = m_globals;
        ReportBuild& report = m_reports[g.report_id];
        if (report.bits == 0)
            report.application = m_application;
        const std::uint64_t total = std::uint64_t(g.report_size) * g.report_count;
        if (report.bits + total > std::uint64_t(kMaxReportBytes - 1) * 8)
            fail("input report longer than " + std::to_string(kMaxReportBytes) + " bytes");
        const bool constant = flags & 0x1, variable = flags & 0x2, relative = flags & 0x4;
        if (!constant && variable && g.report_size >= 1 && g.report_size <= 32)
            for (std::uint32_t i = 0; i < g.report_count; ++i)
                add_field(report, usage_at(i), report.bits + i * g.report_size, relative);
        report.bits += std::uint32_t(total);
    }

    void add_field(ReportBuild& report, std::uint32_t usage, std::uint32_t bit, bool relative) {
        bool from_button = false;
        const std::optional<PenUsage> pen = pen_usage_of(usage, from_button);
        if (!pen)
            return;
        if (relative && (*pen == PenUsage::X || *pen == PenUsage::Y))
            return; // a mouse's motion, not a position on the tablet
        PenField& f =
            from_button ? report.from_buttons[std::size_t(*pen)] : report.layout.field(*pen);
        if (f.present())
            return; // the first declaration wins
        const Globals& g = m_globals;
        f.pieces[0] = {.offset = bit, .size = std::uint8_t(g.report_size)};
        f.piece_count = 1;
        f.logical_min = g.logical_min;
        // A negative minimum makes the maximum signed too; otherwise it is unsigned, as Linux
        // reads it (26 FF FF is 65535 when the minimum is 0).
        f.logical_max = g.logical_min < 0 ? g.logical_max_signed : g.logical_max_unsigned;
        f.is_signed = g.logical_min < 0;
        f.physical_min = g.physical_set ? g.physical_min : f.logical_min;
        f.physical_max = g.physical_set && g.physical_max != 0 ? g.physical_max : f.logical_max;
        f.unit = g.unit;
        f.unit_exponent = g.unit_exponent;
    }

    ReportDescriptor finish() {
        ReportDescriptor out;
        out.uses_report_ids = m_uses_ids;
        out.applications = m_applications;
        const std::uint32_t id_bits = m_uses_ids ? 8 : 0;
        for (auto& [id, report] : m_reports) {
            if (report.bits == 0)
                continue;
            const std::uint32_t size = (id_bits + report.bits + 7) / 8;
            out.input_reports.push_back(
                {.report_id = id, .size_bytes = size, .application = report.application});
            PenReportLayout& layout = report.layout;
            for (std::size_t u = 0; u < kPenUsageCount; ++u)
                if (!layout.fields[u].present() && report.from_buttons[u].present())
                    layout.fields[u] = report.from_buttons[u];
            const bool pen = layout.has(PenUsage::X) && layout.has(PenUsage::Y) &&
                             (layout.has(PenUsage::TipPressure) ||
                              layout.has(PenUsage::TipSwitch) || layout.has(PenUsage::InRange));
            if (!pen)
                continue;
            layout.report_id = id;
            layout.size_bytes = size;
            for (PenField& f : layout.fields)
                if (f.present())
                    f.pieces[0].offset += id_bits;
            out.pen_reports.push_back(layout);
        }
        return out;
    }

    std::span<const std::uint8_t> m_bytes;
    std::size_t m_item_offset = 0;
    Globals m_globals;
    std::vector<Globals> m_stack;
    std::vector<UsageRange> m_usages;
    std::optional<std::uint32_t> m_usage_min;
    std::size_t m_depth = 0;
    std::uint32_t m_application = 0;
    std::vector<std::uint32_t> m_applications;
    bool m_uses_ids = false;
    std::map<std::uint8_t, ReportBuild> m_reports;
};

} // namespace

ReportDescriptor parse_report_descriptor(std::span<const std::uint8_t> bytes) {
    return Parser(bytes).run();
}

} // namespace capriccio::tablet
