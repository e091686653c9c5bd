#include "capriccio/tablet/tablet_reader.h"

#include <array>
#include <utility>

namespace capriccio::tablet {

std::string TabletDeviceInfo::id() const {
    return std::to_string(bus) + ":" + std::to_string(address) + ":" + std::to_string(interface);
}

TabletReader::TabletReader(OpenedTablet tablet, ReaderCallbacks callbacks,
                           std::function<double()> clock)
    : m_tablet(std::move(tablet)), m_callbacks(std::move(callbacks)), m_clock(std::move(clock)) {
    if (!m_clock) {
        const auto start = std::chrono::steady_clock::now();
        m_clock = [start] {
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        };
    }
    m_thread = std::thread([this] { loop(); });
}

TabletReader::~TabletReader() {
    stop();
    if (m_thread.joinable())
        m_thread.join();
    m_tablet.transport.reset(); // releases the interface, reattaching the kernel driver
}

void TabletReader::stop() noexcept {
    m_stop = true;
}

void TabletReader::loop() {
    std::array<std::uint8_t, 512> buffer{};
    PenSample last;
    bool pen_near = false; // the last sample had the pen in range or down
    while (!m_stop) {
        const ReadResult r = m_tablet.transport->read(buffer, kPollInterval);
        if (r.status == ReadStatus::Timeout)
            continue;
        if (r.status == ReadStatus::Disconnected) {
            if (pen_near && m_callbacks.sample) {
                // End the stroke where it was: same position, pen lifted and gone.
                PenSample lift = last;
                lift.time = m_clock();
                lift.tip = false;
                lift.in_range = false;
                lift.pressure = 0;
                lift.pressure_raw = 0;
                lift.buttons = 0;
                lift.unplugged = true;
                m_callbacks.sample(lift);
            }
            if (m_callbacks.disconnected)
                m_callbacks.disconnected(m_tablet.info);
            break;
        }
        ++m_reports;
        const std::size_t n = std::min(r.size, buffer.size());
        if (auto s = m_tablet.decoder.decode(std::span(buffer.data(), n), m_clock())) {
            ++m_samples;
            last = *s;
            pen_near = s->in_range || s->tip;
            if (m_callbacks.sample)
                m_callbacks.sample(*s);
        }
    }
    m_finished = true;
}

} // namespace capriccio::tablet
