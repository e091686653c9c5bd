#include "capriccio/tablet/usb_tablets.h"

#include "capriccio/tablet/hid_descriptor.h"
#include "capriccio/tablet/vendor_protocols.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <libusb.h>

namespace capriccio::tablet {
namespace {

constexpr unsigned kControlTimeoutMs = 1000;
constexpr std::uint8_t kHidClass = 3;
constexpr std::uint8_t kReportDescriptorType = 0x22;
constexpr std::uint16_t kEnglish = 0x0409;
// bmRequestType values (libusb's enums of different types cannot be or-ed in C++20).
constexpr std::uint8_t kInStandardInterface = 0x81;
constexpr std::uint8_t kOutClassInterface = 0x21;

std::string usb_error(int code) {
    return libusb_strerror(static_cast<libusb_error>(code));
}

TabletOpenError open_error(int code, const std::string& what) {
    using R = TabletOpenError::Reason;
    const R reason = code == LIBUSB_ERROR_ACCESS      ? R::PermissionDenied
                     : code == LIBUSB_ERROR_BUSY      ? R::Busy
                     : code == LIBUSB_ERROR_NO_DEVICE ? R::Gone
                                                      : R::Other;
    return TabletOpenError(reason, what + ": " + usb_error(code));
}

/// A libusb device list, freed on scope exit.
struct DeviceList {
    libusb_device** list = nullptr;
    ssize_t count = 0;
    explicit DeviceList(libusb_context* ctx) : count(libusb_get_device_list(ctx, &list)) {}
    ~DeviceList() {
        if (list)
            libusb_free_device_list(list, 1);
    }
    DeviceList(const DeviceList&) = delete;
    DeviceList& operator=(const DeviceList&) = delete;
};

struct ConfigDescriptor {
    libusb_config_descriptor* config = nullptr;
    explicit ConfigDescriptor(libusb_device* d) {
        if (libusb_get_active_config_descriptor(d, &config) != 0)
            config = nullptr;
    }
    ~ConfigDescriptor() {
        if (config)
            libusb_free_config_descriptor(config);
    }
    ConfigDescriptor(const ConfigDescriptor&) = delete;
    ConfigDescriptor& operator=(const ConfigDescriptor&) = delete;
};

/// "1-2.3": the sysfs name of a device.
std::string sysfs_name(libusb_device* d) {
    std::array<std::uint8_t, 8> ports{};
    const int n = libusb_get_port_numbers(d, ports.data(), int(ports.size()));
    std::string s = std::to_string(libusb_get_bus_number(d)) + "-";
    for (int i = 0; i < n; ++i)
        s += (i ? "." : "") + std::to_string(ports[std::size_t(i)]);
    return s;
}

/// The report descriptor from Linux's sysfs, readable without opening the device (hidraw's
/// parent exposes it); empty where there is none.
std::vector<std::uint8_t> sysfs_report_descriptor(libusb_device* d, int config, int interface) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path("/sys/bus/usb/devices") /
                         fmt::format("{}:{}.{}", sysfs_name(d), config, interface);
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const fs::path p = e.path() / "report_descriptor";
        if (!fs::exists(p, ec))
            continue;
        std::ifstream in(p, std::ios::binary);
        return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    }
    return {};
}

/// GET_DESCRIPTOR(report) on an opened device; the interface must be claimed.
std::vector<std::uint8_t> usb_report_descriptor(libusb_device_handle* h, int interface) {
    std::vector<std::uint8_t> buf(4096);
    const int n =
        libusb_control_transfer(h, kInStandardInterface, LIBUSB_REQUEST_GET_DESCRIPTOR,
                                std::uint16_t(kReportDescriptorType << 8), std::uint16_t(interface),
                                buf.data(), std::uint16_t(buf.size()), kControlTimeoutMs);
    buf.resize(n > 0 ? std::size_t(n) : 0);
    return buf;
}

/// The interrupt-IN endpoint of an interface and its packet size.
std::pair<std::uint8_t, int> interrupt_in(libusb_device* d, int interface) {
    ConfigDescriptor c(d);
    if (!c.config)
        return {0, 0};
    for (int i = 0; i < c.config->bNumInterfaces; ++i) {
        const libusb_interface& itf = c.config->interface[i];
        for (int a = 0; a < itf.num_altsetting; ++a) {
            const libusb_interface_descriptor& alt = itf.altsetting[a];
            if (alt.bInterfaceNumber != interface)
                continue;
            for (int e = 0; e < alt.bNumEndpoints; ++e) {
                const libusb_endpoint_descriptor& ep = alt.endpoint[e];
                if ((ep.bEndpointAddress & LIBUSB_ENDPOINT_IN) &&
                    (ep.bmAttributes & 0x3) == LIBUSB_TRANSFER_TYPE_INTERRUPT)
                    return {ep.bEndpointAddress, ep.wMaxPacketSize};
            }
        }
    }
    return {0, 0};
}

class UsbTransport final : public TabletTransport {
public:
    UsbTransport(libusb_device_handle* handle, std::vector<int> interfaces, std::uint8_t endpoint)
        : m_handle(handle), m_interfaces(std::move(interfaces)), m_endpoint(endpoint) {}
    ~UsbTransport() override {
        // Releasing with auto-detach on gives the interface back to the kernel driver.
        for (int i : m_interfaces)
            libusb_release_interface(m_handle, i);
        libusb_close(m_handle);
    }
    UsbTransport(const UsbTransport&) = delete;
    UsbTransport& operator=(const UsbTransport&) = delete;

    ReadResult read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) override {
        int got = 0;
        const int r =
            libusb_interrupt_transfer(m_handle, m_endpoint, buffer.data(), int(buffer.size()), &got,
                                      unsigned(timeout.count()));
        if (r == 0 || (r == LIBUSB_ERROR_OVERFLOW && got > 0))
            return {ReadStatus::Report, std::size_t(got)};
        if (r == LIBUSB_ERROR_TIMEOUT)
            return {ReadStatus::Timeout, 0};
        if (r == LIBUSB_ERROR_INTERRUPTED)
            return {ReadStatus::Timeout, 0};
        return {ReadStatus::Disconnected, 0}; // NO_DEVICE, IO, PIPE: the device is gone
    }

private:
    libusb_device_handle* m_handle;
    std::vector<int> m_interfaces;
    std::uint8_t m_endpoint;
};

/// Closes a handle unless released into a transport.
struct HandleGuard {
    libusb_device_handle* h = nullptr;
    std::vector<int> claimed;
    ~HandleGuard() {
        if (!h)
            return;
        for (int i : claimed)
            libusb_release_interface(h, i);
        libusb_close(h);
    }
};

void claim(HandleGuard& g, int interface, const std::string& what) {
    if (std::find(g.claimed.begin(), g.claimed.end(), interface) != g.claimed.end())
        return;
    if (const int r = libusb_claim_interface(g.h, interface); r != 0)
        throw open_error(r, what + ": claiming interface " + std::to_string(interface));
    g.claimed.push_back(interface);
}

/// Runs a vendor protocol's initialisation step; returns the maxima it learns.
VendorParameters initialise(HandleGuard& g, const VendorProtocol& p, std::uint16_t pid,
                            const std::string& what) {
    if (p.init == InitKind::OutputReport || p.init == InitKind::SetFeature) {
        claim(g, p.init_interface, what);
        std::vector<std::uint8_t> report = p.init_report;
        const std::uint16_t type = p.init == InitKind::OutputReport ? 0x02 : 0x03;
        const int r =
            libusb_control_transfer(g.h, kOutClassInterface, 0x09 /* SET_REPORT */,
                                    std::uint16_t(type << 8 | (report.empty() ? 0 : report[0])),
                                    std::uint16_t(p.init_interface), report.data(),
                                    std::uint16_t(report.size()), kControlTimeoutMs);
        if (r < 0)
            throw open_error(r, what + ": " + std::string(p.name) + " initialisation");
    }
    for (const ParameterBlock& block : p.parameters) {
        std::array<std::uint8_t, 256> buf{};
        // The raw string descriptor (libusb_get_string_descriptor keeps the 2-byte header).
        const int n = libusb_get_string_descriptor(g.h, block.string_index, kEnglish, buf.data(),
                                                   int(buf.size()));
        if (n >= int(block.min_length))
            return parse_parameters(block, std::span(buf.data(), std::size_t(n)));
    }
    if (auto fixed = fixed_parameters(p, pid))
        return *fixed;
    throw TabletOpenError(TabletOpenError::Reason::Other,
                          what + ": the " + std::string(p.name) + " parameters could not be read");
}

class UsbBus final : public TabletBus {
public:
    explicit UsbBus(libusb_context* ctx) : m_ctx(ctx) {}
    ~UsbBus() override {
        m_stop = true;
        if (m_hotplug_registered)
            libusb_hotplug_deregister_callback(m_ctx, m_hotplug);
        if (m_events.joinable())
            m_events.join();
        libusb_exit(m_ctx);
    }
    UsbBus(const UsbBus&) = delete;
    UsbBus& operator=(const UsbBus&) = delete;

    std::vector<TabletDeviceInfo> scan() override {
        std::vector<TabletDeviceInfo> out;
        DeviceList list(m_ctx);
        for (ssize_t i = 0; i < list.count; ++i)
            inspect(list.list[i], out);
        return out;
    }

    OpenedTablet open(const TabletDeviceInfo& info) override {
        const std::string what = fmt::format("{:04x}:{:04x}", info.vid, info.pid);
        libusb_device* device = find(info);
        if (!device)
            throw TabletOpenError(TabletOpenError::Reason::Gone, what + ": unplugged");
        HandleGuard g;
        if (const int r = libusb_open(device, &g.h); r != 0) {
            libusb_unref_device(device);
            g.h = nullptr;
            throw open_error(r, what + ": opening");
        }
        libusb_unref_device(device);
        libusb_set_auto_detach_kernel_driver(g.h, 1);
        const VendorProtocol* vendor = find_vendor_protocol(info.vid, info.pid);
        OpenedTablet t{.info = info};
        if (info.protocol != "hid" && vendor) {
            claim(g, vendor->interface, what);
            const VendorParameters params = initialise(g, *vendor, info.pid, what);
            t.decoder = vendor_decoder(*vendor, params, quirks_for(info.vid, info.pid));
            t.info.interface = vendor->interface;
            t.info.protocol = std::string(vendor->name);
        } else {
            claim(g, info.interface, what);
            std::vector<std::uint8_t> rd =
                sysfs_report_descriptor(libusb_get_device(g.h), configuration(g.h), info.interface);
            if (rd.empty())
                rd = usb_report_descriptor(g.h, info.interface);
            const ReportDescriptor d = parse_report_descriptor(rd);
            if (d.pen_reports.empty())
                throw TabletOpenError(TabletOpenError::Reason::Other, what + ": no pen reports");
            t.decoder = PenDecoder(d.pen_reports, quirks_for(info.vid, info.pid));
        }
        const auto [endpoint, packet] = interrupt_in(libusb_get_device(g.h), t.info.interface);
        if (endpoint == 0)
            throw TabletOpenError(TabletOpenError::Reason::Other,
                                  what + ": no interrupt-IN endpoint");
        t.transport = std::make_unique<UsbTransport>(std::exchange(g.h, nullptr),
                                                     std::move(g.claimed), endpoint);
        return t;
    }

    bool watch(std::function<void(const TabletDeviceInfo&)> arrived) override {
        if (!libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG))
            return false;
        m_arrived = std::move(arrived);
        const int r = libusb_hotplug_register_callback(
            m_ctx, LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED, LIBUSB_HOTPLUG_NO_FLAGS,
            LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY,
            &UsbBus::on_hotplug, this, &m_hotplug);
        if (r != 0)
            return false;
        m_hotplug_registered = true;
        m_events = std::thread([this] { event_loop(); });
        return true;
    }

private:
    static int on_hotplug(libusb_context*, libusb_device* device, libusb_hotplug_event,
                          void* self) {
        // No I/O inside the callback (libusb forbids it): the event thread inspects it.
        auto* bus = static_cast<UsbBus*>(self);
        std::lock_guard lock(bus->m_mutex);
        bus->m_pending.push_back(libusb_ref_device(device));
        return 0;
    }

    void event_loop() {
        while (!m_stop) {
            timeval tv{0, 200000};
            libusb_handle_events_timeout_completed(m_ctx, &tv, nullptr);
            std::vector<libusb_device*> pending;
            {
                std::lock_guard lock(m_mutex);
                pending.swap(m_pending);
            }
            if (pending.empty())
                continue;
            // The kernel binds its HID driver (and the sysfs report descriptor) just after.
            std::this_thread::sleep_for(std::chrono::milliseconds(500));
            for (libusb_device* d : pending) {
                std::vector<TabletDeviceInfo> found;
                inspect(d, found);
                libusb_unref_device(d);
                for (const TabletDeviceInfo& info : found)
                    if (m_arrived && !m_stop)
                        m_arrived(info);
            }
        }
    }

    static int configuration(libusb_device_handle* h) {
        int c = 1;
        if (libusb_get_configuration(h, &c) != 0 || c == 0)
            c = 1;
        return c;
    }

    libusb_device* find(const TabletDeviceInfo& info) {
        DeviceList list(m_ctx);
        for (ssize_t i = 0; i < list.count; ++i) {
            libusb_device* d = list.list[i];
            if (libusb_get_bus_number(d) == info.bus &&
                libusb_get_device_address(d) == info.address)
                return libusb_ref_device(d);
        }
        return nullptr;
    }

    /// The pen interfaces of one device, added to `out`.
    void inspect(libusb_device* d, std::vector<TabletDeviceInfo>& out) {
        libusb_device_descriptor dd{};
        if (libusb_get_device_descriptor(d, &dd) != 0)
            return;
        TabletDeviceInfo base{.vid = dd.idVendor,
                              .pid = dd.idProduct,
                              .bus = libusb_get_bus_number(d),
                              .address = libusb_get_device_address(d)};
        base.name = product_name(d, dd);
        if (const VendorProtocol* v = find_vendor_protocol(dd.idVendor, dd.idProduct)) {
            base.interface = v->interface;
            base.protocol = std::string(v->name);
            out.push_back(base);
            return;
        }
        ConfigDescriptor c(d);
        if (!c.config)
            return;
        bool any = false;
        for (int i = 0; i < c.config->bNumInterfaces; ++i) {
            const libusb_interface& itf = c.config->interface[i];
            if (itf.num_altsetting < 1 || itf.altsetting[0].bInterfaceClass != kHidClass)
                continue;
            const int number = itf.altsetting[0].bInterfaceNumber;
            const std::vector<std::uint8_t> rd =
                sysfs_report_descriptor(d, c.config->bConfigurationValue, number);
            bool pen = false;
            if (!rd.empty()) {
                try {
                    pen = !parse_report_descriptor(rd).pen_reports.empty();
                } catch (const Error&) {
                    pen = false;
                }
            }
            if (pen) {
                TabletDeviceInfo info = base;
                info.interface = number;
                info.protocol = "hid";
                out.push_back(info);
                any = true;
            }
        }
        if (!any && rd_unreadable_tablet(dd.idVendor)) {
            // Without sysfs the descriptor needs the device opened: open() will tell.
            base.interface = 0;
            base.protocol = "hid";
            out.push_back(base);
        }
    }

    static bool rd_unreadable_tablet(std::uint16_t vid) {
        return is_tablet_vendor(vid) && !std::filesystem::exists("/sys/bus/usb/devices");
    }

    std::string product_name(libusb_device* d, const libusb_device_descriptor& dd) {
        std::string name = fmt::format("{:04x}:{:04x}", dd.idVendor, dd.idProduct);
        libusb_device_handle* h = nullptr;
        if (dd.iProduct == 0 || libusb_open(d, &h) != 0)
            return name;
        std::array<unsigned char, 128> buf{};
        const int n =
            libusb_get_string_descriptor_ascii(h, dd.iProduct, buf.data(), int(buf.size()));
        libusb_close(h);
        return n > 0 ? std::string(reinterpret_cast<const char*>(buf.data()), std::size_t(n))
                     : name;
    }

    libusb_context* m_ctx;
    std::function<void(const TabletDeviceInfo&)> m_arrived;
    libusb_hotplug_callback_handle m_hotplug{};
    bool m_hotplug_registered = false;
    std::atomic<bool> m_stop{false};
    std::mutex m_mutex;
    std::vector<libusb_device*> m_pending;
    std::thread m_events;
};

} // namespace

bool is_tablet_vendor(std::uint16_t vid) noexcept {
    // Wacom, Huion/Gaomon, XP-Pen/UGEE, UC-Logic, Waltop, KYE/Genius, Aiptek, VEIKK.
    static constexpr std::array<std::uint16_t, 8> vendors{0x056A, 0x256C, 0x28BD, 0x5543,
                                                          0x172F, 0x0458, 0x08CA, 0x2FEB};
    return std::find(vendors.begin(), vendors.end(), vid) != vendors.end();
}

std::unique_ptr<TabletBus> open_usb_bus(std::string& error) {
    libusb_context* ctx = nullptr;
    if (const int r = libusb_init(&ctx); r != 0) {
        error = "libusb could not start: " + usb_error(r);
        return nullptr;
    }
    return std::make_unique<UsbBus>(ctx);
}

} // namespace capriccio::tablet
