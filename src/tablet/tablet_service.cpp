#include "capriccio/tablet/tablet_service.h"

#include <fmt/format.h>

namespace capriccio::tablet {
namespace {

/// Samples kept for the UI at most (a stalled UI must not grow memory without bound).
constexpr std::size_t kMaxQueued = 4096;

std::string describe(const TabletDeviceInfo& d) {
    return fmt::format("{} ({:04x}:{:04x})", d.name, d.vid, d.pid);
}

} // namespace

TabletService::TabletService(std::unique_ptr<TabletBus> bus, std::string bus_error,
                             std::function<double()> clock)
    : m_bus(std::move(bus)), m_bus_error(std::move(bus_error)), m_clock(std::move(clock)) {}

TabletService::~TabletService() {
    std::map<std::string, std::unique_ptr<TabletReader>> readers;
    {
        std::lock_guard lock(m_mutex);
        readers.swap(m_readers);
    }
    readers.clear(); // joins each reader's thread and releases its interface
}

void TabletService::start() {
    if (!m_bus) {
        say(fmt::format("Pen tablets are not available ({}); the mouse is used.",
                        m_bus_error.empty() ? "no USB access" : m_bus_error));
        return;
    }
    const std::vector<TabletDeviceInfo> found = m_bus->scan();
    for (const TabletDeviceInfo& d : found)
        open_device(d);
    m_bus->watch([this](const TabletDeviceInfo& d) { open_device(d); });
    std::lock_guard lock(m_mutex);
    if (found.empty())
        m_messages.push_back(fmt::format(
            "No pen tablet found; the mouse is used. A tablet plugged in later is picked up "
            "(if it is not, install {}).",
            kUdevRulePath));
}

void TabletService::open_device(const TabletDeviceInfo& device) {
    if (!m_bus)
        return;
    {
        std::lock_guard lock(m_mutex);
        if (m_readers.count(device.id()))
            return;
    }
    try {
        OpenedTablet t = m_bus->open(device);
        const TabletDeviceInfo info = t.info;
        const PenCapabilities caps = t.decoder.capabilities();
        ReaderCallbacks callbacks{
            .sample =
                [this, id = info.id()](const PenSample& s) {
                    std::lock_guard lock(m_mutex);
                    if (m_samples.size() >= kMaxQueued)
                        m_samples.pop_front();
                    m_samples.push_back({id, s});
                },
            .disconnected =
                [this](const TabletDeviceInfo& d) {
                    std::lock_guard lock(m_mutex);
                    m_gone.push_back(d.id());
                    m_messages.push_back("Tablet unplugged: " + describe(d) + ".");
                },
        };
        // Under the lock, so that the reader's first callbacks (an unplug at once) find it.
        std::lock_guard lock(m_mutex);
        m_readers[info.id()] =
            std::make_unique<TabletReader>(std::move(t), std::move(callbacks), m_clock);
        m_capabilities[info.id()] = caps;
        m_messages.push_back(fmt::format("Tablet in use: {}, pressure 0..{}{}.", describe(info),
                                         caps.pressure_max, caps.tilt ? ", tilt" : ""));
    } catch (const TabletOpenError& e) {
        if (e.reason() == TabletOpenError::Reason::PermissionDenied) {
            std::lock_guard lock(m_mutex);
            if (m_said_permission)
                return;
            m_said_permission = true;
            m_messages.push_back(fmt::format(
                "The tablet {} is not in use: no permission to open it ({}). Install {} into "
                "/etc/udev/rules.d/ and replug it; the mouse is used meanwhile.",
                describe(device), e.what(), kUdevRulePath));
        } else {
            say(fmt::format("The tablet {} is not in use: {}", describe(device), e.what()));
        }
    } catch (const Error& e) {
        say(fmt::format("The tablet {} is not in use: {}", describe(device), e.what()));
    }
}

std::vector<TabletSample> TabletService::take_samples() {
    std::vector<std::string> gone;
    std::vector<TabletSample> out;
    std::vector<std::unique_ptr<TabletReader>> finished;
    {
        std::lock_guard lock(m_mutex);
        out.assign(m_samples.begin(), m_samples.end());
        m_samples.clear();
        gone.swap(m_gone);
        for (const std::string& id : gone) {
            auto it = m_readers.find(id);
            if (it != m_readers.end()) {
                finished.push_back(std::move(it->second));
                m_readers.erase(it);
            }
            m_capabilities.erase(id);
        }
    }
    finished.clear(); // joined outside the lock: their callbacks take it
    return out;
}

std::optional<std::string> TabletService::take_message() {
    std::lock_guard lock(m_mutex);
    if (m_messages.empty())
        return std::nullopt;
    std::string m = std::move(m_messages.front());
    m_messages.pop_front();
    return m;
}

std::vector<std::pair<TabletDeviceInfo, PenCapabilities>> TabletService::active() const {
    std::lock_guard lock(m_mutex);
    std::vector<std::pair<TabletDeviceInfo, PenCapabilities>> out;
    for (const auto& [id, reader] : m_readers)
        out.emplace_back(reader->info(), m_capabilities.at(id));
    return out;
}

void TabletService::say(const std::string& message) {
    std::lock_guard lock(m_mutex);
    m_messages.push_back(message);
}

} // namespace capriccio::tablet
