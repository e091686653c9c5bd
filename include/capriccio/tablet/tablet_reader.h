#pragma once
/// Reads one tablet's reports on its own thread, decodes and timestamps them, and hands the
/// samples to a callback. An unplug ends a stroke in progress with a lifting sample.
#include <atomic>
#include <chrono>
#include <functional>
#include <thread>

#include "capriccio/tablet/tablet_transport.h"

namespace capriccio::tablet {

/// What the reader tells its owner, from the reader's thread.
struct ReaderCallbacks {
    std::function<void(const PenSample&)> sample;
    /// The device went away (after the lifting sample, if the pen was in range).
    std::function<void(const TabletDeviceInfo&)> disconnected;
};

class TabletReader {
public:
    /// Starts the thread. `clock` gives the timestamps (seconds); the default is the steady
    /// clock since the reader started.
    TabletReader(OpenedTablet tablet, ReaderCallbacks callbacks,
                 std::function<double()> clock = {});
    /// Stops and joins the thread, then closes the transport (reattaching the kernel driver).
    ~TabletReader();
    TabletReader(const TabletReader&) = delete;
    TabletReader& operator=(const TabletReader&) = delete;

    void stop() noexcept;
    bool running() const noexcept { return !m_finished.load(); }
    const TabletDeviceInfo& info() const noexcept { return m_tablet.info; }
    /// Reports read and samples decoded so far.
    std::size_t reports() const noexcept { return m_reports.load(); }
    std::size_t samples() const noexcept { return m_samples.load(); }

    /// How long one read waits, so that stop() is noticed.
    static constexpr std::chrono::milliseconds kPollInterval{100};

private:
    void loop();

    OpenedTablet m_tablet;
    ReaderCallbacks m_callbacks;
    std::function<double()> m_clock;
    std::atomic<bool> m_stop{false};
    std::atomic<bool> m_finished{false};
    std::atomic<std::size_t> m_reports{0}, m_samples{0};
    std::thread m_thread;
};

} // namespace capriccio::tablet
