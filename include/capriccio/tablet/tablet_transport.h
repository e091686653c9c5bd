#pragma once
/// The seam between the tablet loop and USB: a bus finds and opens tablets, a transport reads
/// one tablet's interrupt reports. libusb implements both (usb_tablets.h); tests use mocks.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "capriccio/core/error.h"
#include "capriccio/tablet/pen_decoder.h"

namespace capriccio::tablet {

/// A pen interface on the bus.
struct TabletDeviceInfo {
    std::uint16_t vid = 0, pid = 0;
    int bus = 0, address = 0, interface = 0;
    std::string name;     ///< the product string when it could be read, else "vid:pid"
    std::string protocol; ///< "hid" (the descriptor's usages) or a vendor protocol's name

    /// "bus:address:interface", stable while the device stays plugged in.
    std::string id() const;
};

/// Why a tablet could not be opened.
class TabletOpenError : public Error {
public:
    enum class Reason { PermissionDenied, Busy, Gone, Other };
    TabletOpenError(Reason reason, const std::string& message) : Error(message), m_reason(reason) {}
    Reason reason() const noexcept { return m_reason; }

private:
    Reason m_reason;
};

enum class ReadStatus {
    Report,       ///< `size` bytes were read
    Timeout,      ///< nothing within the timeout
    Disconnected, ///< the device is gone (unplugged, reset); the transport is finished
};

struct ReadResult {
    ReadStatus status = ReadStatus::Timeout;
    std::size_t size = 0;
};

/// One opened tablet. read() is called from the reader's thread only.
class TabletTransport {
public:
    virtual ~TabletTransport() = default;
    /// Waits up to `timeout` for one interrupt report into `buffer`.
    virtual ReadResult read(std::span<std::uint8_t> buffer, std::chrono::milliseconds timeout) = 0;
};

/// An opened tablet: its transport, how to decode it, and what it is.
struct OpenedTablet {
    TabletDeviceInfo info;
    std::unique_ptr<TabletTransport> transport;
    PenDecoder decoder;
};

/// Finds and opens tablets.
class TabletBus {
public:
    virtual ~TabletBus() = default;
    /// The pen interfaces plugged in now (devices that could not be inspected included, with
    /// protocol empty).
    virtual std::vector<TabletDeviceInfo> scan() = 0;
    /// Opens one (detaching the kernel driver while it is open, initialising vendor modes).
    /// Throws TabletOpenError.
    virtual OpenedTablet open(const TabletDeviceInfo& device) = 0;
    /// Calls `arrived` for each tablet plugged in from now on, from the bus's own thread. A bus
    /// without hot-plug returns false.
    virtual bool watch(std::function<void(const TabletDeviceInfo&)> arrived) = 0;
};

} // namespace capriccio::tablet
