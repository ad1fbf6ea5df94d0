// The PHANTOM backend: a SensAble/3D Systems PHANTOM (Omni, Touch) through the OpenHaptics HD
// API, loaded at run time with dlopen so that kenka builds and runs where the proprietary SDK is
// not installed. The HD scheduler drives the servo loop (1 kHz); each tick reads the stylus,
// asks the servo callback and displays its force, inside one HD frame.
//
// Units and frames: HD gives millimetres and millimetres per second in its own frame (x right,
// y up, z towards the user); kenka's workspace is metres, x right, y away from the user, z up,
// centred on the usable workspace the device reports. Forces are newtons in both.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "kenka/haptics/device.hpp"

namespace kenka::haptics {

// Where the HD library is looked for when none is named: OpenHaptics for Linux installs libHD.so
// (with its version suffix) in /usr/lib.
std::vector<std::string> default_hd_library_names();

class PhantomDevice final : public Device {
 public:
  // Loads the HD library (`library`, or $KENKA_HD_LIBRARY, or the default names in turn), opens
  // the device (`device_name`, or the default device) and reads its limits. Throws DeviceError
  // naming what is missing: the library (and every path tried), a symbol, or the device (with
  // the HD error text).
  explicit PhantomDevice(const std::string& library = "", const std::string& device_name = "");
  ~PhantomDevice() override;
  PhantomDevice(const PhantomDevice&) = delete;
  PhantomDevice& operator=(const PhantomDevice&) = delete;

  std::string name() const override { return model_; }
  DeviceLimits limits() const override { return limits_; }
  void start(ServoCallback servo) override;
  void stop() override;
  ServoStats servo_stats() const override;

  // The library actually loaded.
  const std::string& library_path() const { return library_; }
  // HD errors met inside the servo loop (each stops nothing by itself; the first is kept).
  std::uint64_t frame_errors() const { return frame_errors_.load(); }
  std::string first_frame_error() const;

  struct Api;  // the HD entry points (phantom_device.cpp)

 private:
  static unsigned servo_tick(void* self);
  unsigned tick();
  std::unique_ptr<Api> api_;
  std::string library_, model_;
  unsigned handle_ = 0xFFFFFFFFu;
  unsigned long scheduled_ = 0;
  bool running_ = false;
  DeviceLimits limits_;
  Vec3 centre_hd_mm_ = Vec3::Zero();
  ServoCallback servo_;
  std::atomic<std::uint64_t> frame_errors_{0};
  mutable std::mutex mutex_;  // the meter and the first error, read from other threads
  PeriodMeter meter_;
  std::string first_error_;
  double t0_s_ = -1.0;
};

}  // namespace kenka::haptics
