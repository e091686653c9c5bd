#pragma once
/// The libusb implementation of TabletBus: pen tablets among the USB HID interfaces, opened
/// with the kernel driver detached while in use (libusb's auto-detach reattaches it when the
/// interface is released), vendor modes initialised, hot-plug through libusb's hotplug events.
#include <memory>
#include <string>

#include "capriccio/tablet/tablet_transport.h"

namespace capriccio::tablet {

/// USB vendors that make pen tablets; their devices are inspected even when the report
/// descriptor cannot be read without opening them.
bool is_tablet_vendor(std::uint16_t vid) noexcept;

/// A bus over libusb, or null with `error` set when libusb cannot start (no USB in a container).
std::unique_ptr<TabletBus> open_usb_bus(std::string& error);

} // namespace capriccio::tablet
