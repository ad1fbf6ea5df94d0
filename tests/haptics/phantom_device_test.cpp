// The PHANTOM backend against the fake HD library the tests build (fake_hd.c): the calls it
// makes and their order, the unit and frame conversions, and the errors a user meets when the
// library, a symbol or the device is missing.
#include "kenka/haptics/phantom_device.hpp"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace kenka::haptics {
namespace {

// The fake's controls, found in the same loaded copy the backend uses.
struct Fake {
  void* lib = dlopen(KENKA_FAKE_HD, RTLD_NOW | RTLD_LOCAL);
  template <typename F>
  F get(const char* name) {
    return reinterpret_cast<F>(dlsym(lib, name));
  }
  void reset() { get<void (*)()>("fake_hd_reset")(); }
  std::vector<std::string> log() {
    std::vector<std::string> out;
    std::istringstream in(get<const char* (*)()>("fake_hd_log")());
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  }
  int run_frames(int n) { return get<int (*)(int)>("fake_hd_run_frames")(n); }
  int violations() { return get<int (*)()>("fake_hd_violations")(); }
  bool force_enabled() { return get<int (*)()>("fake_hd_force_enabled")() != 0; }
  void pose(const double p[3], const double v[3], int buttons) {
    get<void (*)(const double*, const double*, int)>("fake_hd_set_pose")(p, v, buttons);
  }
  Vec3 force() {
    double f[3];
    get<void (*)(double*)>("fake_hd_last_force")(f);
    return Vec3(f[0], f[1], f[2]);
  }
  void fail(const char* call) { get<void (*)(const char*)>("fake_hd_fail")(call); }
  ~Fake() {
    if (lib) dlclose(lib);
  }
};

std::size_t index_of(const std::vector<std::string>& log, const std::string& prefix, std::size_t from = 0) {
  for (std::size_t i = from; i < log.size(); ++i)
    if (log[i].rfind(prefix, 0) == 0) return i;
  return std::string::npos;
}

class PhantomDeviceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_NE(fake.lib, nullptr) << dlerror();
    fake.reset();
  }
  Fake fake;
};

TEST_F(PhantomDeviceTest, OpensTheDeviceAndReadsItsLimitsInHdUnits) {
  PhantomDevice dev(KENKA_FAKE_HD);
  EXPECT_EQ(dev.name(), "PHANTOM Fake Omni");
  const DeviceLimits l = dev.limits();
  // The fake's usable box is 160 x 120 x 70 mm (HD x, y, z): kenka's x, z up, y forward.
  EXPECT_NEAR(l.workspace_half_m.x(), 0.080, 1e-12);
  EXPECT_NEAR(l.workspace_half_m.y(), 0.035, 1e-12);
  EXPECT_NEAR(l.workspace_half_m.z(), 0.060, 1e-12);
  EXPECT_DOUBLE_EQ(l.max_force_n, 3.3);
  EXPECT_DOUBLE_EQ(l.max_continuous_force_n, 0.88);
  EXPECT_NEAR(l.max_stiffness_n_m, 1020.0, 1e-9);  // 1.02 N/mm
  const auto log = fake.log();
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log[0], "hdInitDevice(default)");
  EXPECT_NE(index_of(log, "hdGetDoublev(0x2551)"), std::string::npos);  // usable workspace
  EXPECT_NE(index_of(log, "hdGetDoublev(0x2604)"), std::string::npos);  // continuous force
  EXPECT_NE(index_of(log, "hdGetDoublev(0x2602)"), std::string::npos);  // stiffness
  EXPECT_EQ(fake.violations(), 0);
}

TEST_F(PhantomDeviceTest, RunsTheServoLoopInHdFramesInTheRightOrder) {
  {
    PhantomDevice dev(KENKA_FAKE_HD);
    std::vector<DeviceReading> seen;
    dev.start([&](const DeviceReading& r) {
      seen.push_back(r);
      return Vec3(0.1, 0.2, 0.3);  // x right, y away, z up (N)
    });
    EXPECT_TRUE(fake.force_enabled());
    // The stylus 10 mm right of, 20 mm above and 30 mm nearer than the workspace's centre
    // (0, 40, -15) mm, moving 100 mm/s up; the front button held.
    const double p[3] = {10.0, 60.0, 15.0}, v[3] = {0.0, 100.0, 0.0};
    fake.pose(p, v, 1);
    ASSERT_EQ(fake.run_frames(3), 3);
    ASSERT_EQ(seen.size(), 3u);
    EXPECT_NEAR(seen[0].position_m.x(), 0.010, 1e-12);
    EXPECT_NEAR(seen[0].position_m.y(), -0.030, 1e-12);  // nearer the user: negative y
    EXPECT_NEAR(seen[0].position_m.z(), 0.020, 1e-12);
    EXPECT_NEAR(seen[0].velocity_m_s.z(), 0.100, 1e-12);
    EXPECT_EQ(seen[0].buttons, kButton1);
    // The force in HD's frame: x right, y up, z towards the user.
    const Vec3 f = fake.force();
    EXPECT_DOUBLE_EQ(f.x(), 0.1);
    EXPECT_DOUBLE_EQ(f.y(), 0.3);
    EXPECT_DOUBLE_EQ(f.z(), -0.2);
    dev.stop();
    EXPECT_FALSE(fake.force_enabled());
  }
  const auto log = fake.log();
  // Start: force output on, the callback scheduled, the rate set, the scheduler started.
  const std::size_t enable = index_of(log, "hdEnable(0x4000)"), sched = index_of(log, "hdScheduleAsynchronous"),
                    rate = index_of(log, "hdSetSchedulerRate(1000)"), go = index_of(log, "hdStartScheduler");
  ASSERT_NE(go, std::string::npos);
  EXPECT_LT(enable, sched);
  EXPECT_LT(sched, rate);
  EXPECT_LT(rate, go);
  // Each frame: begin, position, velocity, buttons, force, end.
  std::size_t at = go;
  for (int frame = 0; frame < 3; ++frame) {
    const std::size_t b = index_of(log, "hdBeginFrame", at);
    ASSERT_NE(b, std::string::npos);
    EXPECT_EQ(log[b + 1], "hdGetDoublev(0x2050)");
    EXPECT_EQ(log[b + 2], "hdGetDoublev(0x2051)");
    EXPECT_EQ(log[b + 3], "hdGetIntegerv(0x2000)");
    EXPECT_EQ(log[b + 4].rfind("hdSetDoublev(0x2700", 0), 0u);
    EXPECT_EQ(log[b + 5].rfind("hdEndFrame", 0), 0u);
    at = b + 6;
  }
  // Stop: the scheduler stopped, the callback unscheduled, force output off, the device released.
  const std::size_t stop = index_of(log, "hdStopScheduler"), unsched = index_of(log, "hdUnschedule"),
                    off = index_of(log, "hdDisable(0x4000)"), release = index_of(log, "hdDisableDevice");
  ASSERT_NE(release, std::string::npos);
  EXPECT_LT(stop, unsched);
  EXPECT_LT(unsched, off);
  EXPECT_LT(off, release);
  EXPECT_EQ(fake.violations(), 0) << "a call a real device refuses";
}

TEST_F(PhantomDeviceTest, ANotFiniteForceIsSentAsZero) {
  PhantomDevice dev(KENKA_FAKE_HD);
  dev.start([](const DeviceReading&) { return Vec3(std::nan(""), 0.0, 0.0); });
  fake.run_frames(1);
  EXPECT_EQ(fake.force(), Vec3::Zero());
}

TEST_F(PhantomDeviceTest, AMissingLibraryIsNamedWithWhatToDo) {
  try {
    PhantomDevice dev("/nonexistent/libHD.so");
    FAIL() << "opened a library that is not there";
  } catch (const DeviceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("could not be loaded"), std::string::npos) << m;
    EXPECT_NE(m.find("/nonexistent/libHD.so"), std::string::npos) << m;
    EXPECT_NE(m.find("--device sim"), std::string::npos) << m;
  }
}

TEST_F(PhantomDeviceTest, ALibraryThatIsNotHdIsSaidSo) {
  try {
    PhantomDevice dev("libm.so.6");
    FAIL() << "took libm for the HD library";
  } catch (const DeviceError& e) {
    EXPECT_NE(std::string(e.what()).find("has no hdInitDevice"), std::string::npos) << e.what();
  }
}

TEST_F(PhantomDeviceTest, ADeviceThatDoesNotAnswerGivesTheHdErrorText) {
  fake.fail("hdInitDevice");
  try {
    PhantomDevice dev(KENKA_FAKE_HD);
    FAIL() << "opened a device that failed to initialise";
  } catch (const DeviceError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no PHANTOM answered"), std::string::npos) << m;
    EXPECT_NE(m.find("Communication error"), std::string::npos) << m;
    EXPECT_NE(m.find("0x0302"), std::string::npos) << m;
  }
}

TEST_F(PhantomDeviceTest, ASchedulerThatFailsToStartLeavesForceOff) {
  PhantomDevice dev(KENKA_FAKE_HD);
  fake.fail("hdStartScheduler");
  EXPECT_THROW(dev.start([](const DeviceReading&) { return Vec3::Zero(); }), DeviceError);
  EXPECT_FALSE(fake.force_enabled());
}

}  // namespace
}  // namespace kenka::haptics
