#pragma once
/// The tablets of a session: opens every pen tablet on the bus and any plugged in later, runs a
/// TabletReader for each, and queues their samples for the UI thread. When none can be used it
/// says why, once, naming the udev rule that gives access.
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "capriccio/tablet/tablet_reader.h"
#include "capriccio/tablet/tablet_transport.h"

namespace capriccio::tablet {

/// The rule shipped in the repository that lets a user open tablets without root.
inline constexpr const char* kUdevRulePath = "docs/udev/70-capriccio-tablets.rules";

/// A sample and the tablet it came from.
struct TabletSample {
    std::string device; ///< TabletDeviceInfo::id()
    PenSample sample;
};

class TabletService {
public:
    /// `bus` may be null (libusb could not start): then the service only reports why.
    /// `bus_error` says what went wrong in that case. `clock` stamps the samples (seconds).
    explicit TabletService(std::unique_ptr<TabletBus> bus, std::string bus_error = {},
                           std::function<double()> clock = {});
    ~TabletService();
    TabletService(const TabletService&) = delete;
    TabletService& operator=(const TabletService&) = delete;

    /// Opens the tablets plugged in now and watches for more.
    void start();
    /// Samples since the last call, in order. Also forgets tablets that went away.
    std::vector<TabletSample> take_samples();
    /// A line for the user, once per distinct situation (no tablet, no permission, a tablet
    /// connected or unplugged), or nullopt.
    std::optional<std::string> take_message();
    /// The tablets open now, with what they can do.
    std::vector<std::pair<TabletDeviceInfo, PenCapabilities>> active() const;
    /// Opens one tablet (also what hot-plug calls). Failures become messages, never throws.
    void open_device(const TabletDeviceInfo& device);

private:
    void say(const std::string& message);

    std::unique_ptr<TabletBus> m_bus;
    std::string m_bus_error;
    std::function<double()> m_clock;
    mutable std::mutex m_mutex;
    std::map<std::string, std::unique_ptr<TabletReader>> m_readers;
    std::map<std::string, PenCapabilities> m_capabilities;
    std::vector<std::string> m_gone; ///< readers whose device left, to be joined
    std::deque<TabletSample> m_samples;
    std::deque<std::string> m_messages;
    bool m_said_permission = false;
};

} // namespace capriccio::tablet
