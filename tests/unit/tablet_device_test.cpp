// The tablet loop against mock transports: reads on its own thread, timeouts, an unplug in the
// middle of a stroke (which must lift the pen), permission denied (one clear message naming
// the udev rule), hot-plug arrival.
#include "capriccio/tablet/tablet_reader.h"
#include "capriccio/tablet/tablet_service.h"
#include "mock_pen.h"

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

namespace capriccio::tablet {
namespace {

PenReportLayout simple_layout() {
    return test::mock_pen_layout(1000, 1000, 1000);
}

std::vector<std::uint8_t> report(bool tip, bool near, int x, int y, int p) {
    return test::mock_pen_report(tip, near, x, y, p);
}

/// Plays a script of reads: reports, timeouts and finally Disconnected (or timeouts forever).
class ScriptedTransport final : public TabletTransport {
public:
    struct Step {
        ReadStatus status;
        std::vector<std::uint8_t> bytes;
    };
    ScriptedTransport(std::deque<Step> steps, bool disconnect_at_end, std::atomic<int>* closed)
        : m_steps(std::move(steps)), m_disconnect(disconnect_at_end), m_closed(closed) {}
    ~ScriptedTransport() override {
        if (m_closed)
            ++*m_closed;
    }
    ReadResult read(std::span<std::uint8_t> buffer, std::chrono::milliseconds) override {
        ++reads;
        if (m_steps.empty()) {
            if (m_disconnect)
                return {ReadStatus::Disconnected, 0};
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
            return {ReadStatus::Timeout, 0};
        }
        Step s = std::move(m_steps.front());
        m_steps.pop_front();
        if (s.status != ReadStatus::Report)
            return {s.status, 0};
        const std::size_t n = std::min(buffer.size(), s.bytes.size());
        std::copy_n(s.bytes.begin(), n, buffer.begin());
        return {ReadStatus::Report, n};
    }
    std::atomic<int> reads{0};

private:
    std::deque<Step> m_steps;
    bool m_disconnect;
    std::atomic<int>* m_closed;
};

/// Collects samples from the reader's thread and waits for the end.
struct Collector {
    std::mutex mutex;
    std::condition_variable cv;
    std::vector<PenSample> samples;
    bool disconnected = false;

    ReaderCallbacks callbacks() {
        return {.sample =
                    [this](const PenSample& s) {
                        std::lock_guard lock(mutex);
                        samples.push_back(s);
                        cv.notify_all();
                    },
                .disconnected =
                    [this](const TabletDeviceInfo&) {
                        std::lock_guard lock(mutex);
                        disconnected = true;
                        cv.notify_all();
                    }};
    }
    bool wait_for(std::function<bool()> done) {
        std::unique_lock lock(mutex);
        return cv.wait_for(lock, std::chrono::seconds(5), done);
    }
};

OpenedTablet opened(std::deque<ScriptedTransport::Step> steps, bool disconnect,
                    std::atomic<int>* closed = nullptr) {
    return {.info = {.vid = 0x1234, .pid = 0x5678, .bus = 1, .address = 7, .name = "Mock"},
            .transport = std::make_unique<ScriptedTransport>(std::move(steps), disconnect, closed),
            .decoder = PenDecoder({simple_layout()})};
}

using Step = ScriptedTransport::Step;

TEST(TabletDevice, ReaderDecodesReportsAcrossTimeoutsOnItsOwnThread) {
    Collector c;
    std::atomic<int> closed{0};
    const auto caller = std::this_thread::get_id();
    std::thread::id reader_thread;
    double clock = 0;
    {
        ReaderCallbacks cb = c.callbacks();
        auto inner = cb.sample;
        cb.sample = [&, inner](const PenSample& s) {
            reader_thread = std::this_thread::get_id();
            inner(s);
        };
        TabletReader reader(opened({{ReadStatus::Report, report(false, true, 100, 200, 0)},
                                    {ReadStatus::Timeout, {}},
                                    {ReadStatus::Report, {0x05, 0x00}}, // another report id
                                    {ReadStatus::Timeout, {}},
                                    {ReadStatus::Report, report(true, true, 500, 250, 1000)}},
                                   false, &closed),
                            std::move(cb), [&clock] { return clock += 0.25; });
        ASSERT_TRUE(c.wait_for([&] { return c.samples.size() == 2; }));
        EXPECT_EQ(reader.reports(), 3u);
        EXPECT_EQ(reader.samples(), 2u);
        EXPECT_TRUE(reader.running());
        EXPECT_EQ(closed.load(), 0);
    } // stops, joins and closes the transport
    EXPECT_EQ(closed.load(), 1);
    EXPECT_NE(reader_thread, caller);
    ASSERT_EQ(c.samples.size(), 2u);
    EXPECT_DOUBLE_EQ(c.samples[0].x, 0.1);
    EXPECT_FALSE(c.samples[0].tip);
    EXPECT_TRUE(c.samples[1].tip);
    EXPECT_FLOAT_EQ(c.samples[1].pressure, 1.0f);
    EXPECT_LT(c.samples[0].time, c.samples[1].time); // timestamps from the clock, in order
    EXPECT_FALSE(c.disconnected);
}

TEST(TabletDevice, UnplugMidStrokeLiftsThePenWhereItWas) {
    Collector c;
    TabletReader reader(opened({{ReadStatus::Report, report(true, true, 300, 300, 600)},
                                {ReadStatus::Report, report(true, true, 400, 310, 700)},
                                {ReadStatus::Disconnected, {}}},
                               true),
                        c.callbacks());
    ASSERT_TRUE(c.wait_for([&] { return c.disconnected; }));
    ASSERT_EQ(c.samples.size(), 3u);
    const PenSample& lift = c.samples.back();
    EXPECT_TRUE(lift.unplugged);
    EXPECT_FALSE(lift.tip);
    EXPECT_FALSE(lift.in_range);
    EXPECT_EQ(lift.pressure, 0.0f);
    EXPECT_DOUBLE_EQ(lift.x, 0.4); // at the last position
    EXPECT_DOUBLE_EQ(lift.y, 0.31);
    EXPECT_TRUE(c.wait_for([&] { return !reader.running(); }));
}

TEST(TabletDevice, UnplugWhileAwayAddsNoSample) {
    Collector c;
    TabletReader reader(opened({{ReadStatus::Report, report(false, false, 1, 1, 0)},
                                {ReadStatus::Disconnected, {}}},
                               true),
                        c.callbacks());
    ASSERT_TRUE(c.wait_for([&] { return c.disconnected; }));
    EXPECT_EQ(c.samples.size(), 1u);
}

/// A bus with scripted devices: some open, some refuse.
class MockBus final : public TabletBus {
public:
    std::vector<TabletDeviceInfo> devices;
    std::map<int, TabletOpenError::Reason> refuse; ///< by address
    std::function<void(const TabletDeviceInfo&)> arrived;
    std::atomic<int> opens{0};

    std::vector<TabletDeviceInfo> scan() override { return devices; }
    OpenedTablet open(const TabletDeviceInfo& d) override {
        ++opens;
        if (auto it = refuse.find(d.address); it != refuse.end())
            throw TabletOpenError(it->second, "mock: LIBUSB_ERROR_ACCESS");
        OpenedTablet t = opened({{ReadStatus::Report, report(true, true, 10, 20, 30)}}, false);
        t.info = d;
        return t;
    }
    bool watch(std::function<void(const TabletDeviceInfo&)> f) override {
        arrived = std::move(f);
        return true;
    }
};

std::vector<std::string> all_messages(TabletService& s) {
    std::vector<std::string> out;
    while (auto m = s.take_message())
        out.push_back(*m);
    return out;
}

TEST(TabletDevice, PermissionDeniedSaysOnceWhichUdevRuleFixesIt) {
    auto bus = std::make_unique<MockBus>();
    for (int a : {3, 4})
        bus->devices.push_back(
            {.vid = 0x256C, .pid = 0x006D, .bus = 1, .address = a, .name = "Huion"});
    bus->refuse = {{3, TabletOpenError::Reason::PermissionDenied},
                   {4, TabletOpenError::Reason::PermissionDenied}};
    MockBus* raw = bus.get();
    TabletService service(std::move(bus));
    service.start();
    const auto messages = all_messages(service);
    ASSERT_EQ(messages.size(), 1u); // two devices refused, one message
    EXPECT_NE(messages[0].find("70-capriccio-tablets.rules"), std::string::npos);
    EXPECT_NE(messages[0].find("permission"), std::string::npos);
    EXPECT_NE(messages[0].find("mouse"), std::string::npos);
    EXPECT_EQ(raw->opens.load(), 2);
    EXPECT_TRUE(service.active().empty());
    EXPECT_TRUE(service.take_samples().empty());
    // A later refusal (hot-plug) does not repeat it.
    raw->arrived({.vid = 0x256C, .pid = 0x006D, .bus = 1, .address = 3, .name = "Huion"});
    EXPECT_FALSE(service.take_message());
}

TEST(TabletDevice, NoTabletAndNoUsbEachSayWhyOnce) {
    TabletService empty(std::make_unique<MockBus>());
    empty.start();
    const auto m = all_messages(empty);
    ASSERT_EQ(m.size(), 1u);
    EXPECT_NE(m[0].find("No pen tablet"), std::string::npos);

    TabletService none(nullptr, "libusb could not start: no such file");
    none.start();
    const auto n = all_messages(none);
    ASSERT_EQ(n.size(), 1u);
    EXPECT_NE(n[0].find("libusb could not start"), std::string::npos);
}

TEST(TabletDevice, HotPluggedTabletStreamsSamples) {
    auto bus = std::make_unique<MockBus>();
    MockBus* raw = bus.get();
    TabletService service(std::move(bus));
    service.start();
    all_messages(service);
    ASSERT_TRUE(raw->arrived);
    const TabletDeviceInfo d{.vid = 0x28BD, .pid = 0x0935, .bus = 2, .address = 9, .name = "Deco"};
    raw->arrived(d);
    raw->arrived(d); // the same device twice is opened once
    EXPECT_EQ(raw->opens.load(), 1);
    ASSERT_EQ(service.active().size(), 1u);
    EXPECT_EQ(service.active()[0].second.pressure_max, 1000);
    std::vector<TabletSample> got;
    for (int i = 0; i < 500 && got.empty(); ++i) {
        got = service.take_samples();
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_EQ(got.size(), 1u);
    EXPECT_EQ(got[0].device, d.id());
    EXPECT_TRUE(got[0].sample.tip);
    EXPECT_NE(all_messages(service).at(0).find("Tablet in use"), std::string::npos);
}

/// A bus whose tablet is unplugged during a stroke.
class UnplugBus final : public TabletBus {
public:
    std::vector<TabletDeviceInfo> scan() override {
        return {{.vid = 0x056A, .pid = 0x0061, .bus = 1, .address = 5, .name = "PenPartner"}};
    }
    OpenedTablet open(const TabletDeviceInfo& d) override {
        OpenedTablet t = opened({{ReadStatus::Report, report(true, true, 500, 500, 800)},
                                 {ReadStatus::Disconnected, {}}},
                                true);
        t.info = d;
        return t;
    }
    bool watch(std::function<void(const TabletDeviceInfo&)>) override { return false; }
};

TEST(TabletDevice, ServiceEndsTheStrokeAndForgetsAnUnpluggedTablet) {
    TabletService service(std::make_unique<UnplugBus>());
    service.start();
    std::vector<TabletSample> got;
    for (int i = 0; i < 1000 && got.size() < 2; ++i) {
        for (TabletSample& s : service.take_samples())
            got.push_back(s);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_EQ(got.size(), 2u);
    EXPECT_TRUE(got[0].sample.tip);
    EXPECT_TRUE(got[1].sample.unplugged);
    EXPECT_FALSE(got[1].sample.tip);
    std::vector<std::string> messages;
    for (int i = 0; i < 1000 && !service.active().empty(); ++i) {
        service.take_samples(); // joins the finished reader
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    EXPECT_TRUE(service.active().empty());
    messages = all_messages(service);
    ASSERT_EQ(messages.size(), 2u);
    EXPECT_NE(messages[0].find("Tablet in use"), std::string::npos);
    EXPECT_NE(messages[1].find("unplugged"), std::string::npos);
}

} // namespace
} // namespace capriccio::tablet
