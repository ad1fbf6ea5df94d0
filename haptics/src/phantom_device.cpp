#include "kenka/haptics/phantom_device.hpp"

#include <dlfcn.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

namespace kenka::haptics {

namespace {

// From OpenHaptics' hdDefines.h and hdScheduler.h (OpenHaptics 3.x): the types and the enum
// values of the calls used here. The header is not needed to build.
using HHD = unsigned int;
using HDenum = unsigned int;
using HDerror = unsigned int;
using HDCallbackCode = unsigned int;
using HDSchedulerHandle = unsigned long;
struct HDErrorInfo {
  HDerror errorCode;
  int internalErrorCode;
  HHD hHD;
};
using HDSchedulerCallback = HDCallbackCode (*)(void*);

constexpr HDerror HD_SUCCESS = 0x0000;
constexpr HDenum HD_CURRENT_BUTTONS = 0x2000;
constexpr HDenum HD_CURRENT_POSITION = 0x2050;
constexpr HDenum HD_CURRENT_VELOCITY = 0x2051;
constexpr HDenum HD_DEVICE_MODEL_TYPE = 0x2501;
constexpr HDenum HD_USABLE_WORKSPACE_DIMENSIONS = 0x2551;
constexpr HDenum HD_NOMINAL_MAX_STIFFNESS = 0x2602;
constexpr HDenum HD_NOMINAL_MAX_FORCE = 0x2603;
constexpr HDenum HD_NOMINAL_MAX_CONTINUOUS_FORCE = 0x2604;
constexpr HDenum HD_CURRENT_FORCE = 0x2700;
constexpr HDenum HD_FORCE_OUTPUT = 0x4000;
constexpr HHD HD_INVALID_HANDLE = 0xFFFFFFFFu;
constexpr unsigned short HD_DEFAULT_SCHEDULER_PRIORITY = 32767;  // (USHRT_MAX + 0) / 2
constexpr HDCallbackCode HD_CALLBACK_CONTINUE = 1;

// HD frame (x right, y up, z towards the user) to kenka's (x right, y away, z up).
Vec3 from_hd(const double* v) {
  return Vec3(v[0], -v[2], v[1]);
}
void to_hd(const Vec3& k, double* v) {
  v[0] = k.x();
  v[1] = k.z();
  v[2] = -k.y();
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

struct PhantomDevice::Api {
  void* lib = nullptr;
  HHD (*hdInitDevice)(const char*) = nullptr;
  void (*hdDisableDevice)(HHD) = nullptr;
  void (*hdBeginFrame)(HHD) = nullptr;
  void (*hdEndFrame)(HHD) = nullptr;
  void (*hdGetDoublev)(HDenum, double*) = nullptr;
  void (*hdGetIntegerv)(HDenum, int*) = nullptr;
  void (*hdSetDoublev)(HDenum, const double*) = nullptr;
  const char* (*hdGetString)(HDenum) = nullptr;
  void (*hdEnable)(HDenum) = nullptr;
  void (*hdDisable)(HDenum) = nullptr;
  HDErrorInfo (*hdGetError)() = nullptr;
  const char* (*hdGetErrorString)(HDerror) = nullptr;
  void (*hdStartScheduler)() = nullptr;
  void (*hdStopScheduler)() = nullptr;
  HDSchedulerHandle (*hdScheduleAsynchronous)(HDSchedulerCallback, void*, unsigned short) = nullptr;
  void (*hdUnschedule)(HDSchedulerHandle) = nullptr;
  void (*hdSetSchedulerRate)(unsigned long) = nullptr;

  ~Api() {
    if (lib) dlclose(lib);
  }
  template <typename F>
  void bind(F& f, const char* symbol, const std::string& path) {
    void* p = dlsym(lib, symbol);
    if (!p)
      throw DeviceError(path + " has no " + symbol +
                        ": not the OpenHaptics HD library (or an old one); name "
                        "the right one with --hd-library or KENKA_HD_LIBRARY");
    f = reinterpret_cast<F>(p);
  }
  // The HD error pending after a call, as text; empty when none.
  std::string error(const char* call) {
    const HDErrorInfo e = hdGetError();
    if (e.errorCode == HD_SUCCESS) return "";
    const char* text = hdGetErrorString ? hdGetErrorString(e.errorCode) : nullptr;
    char code[96];
    std::snprintf(code, sizeof code, " (HD error 0x%04x, device code %d)", e.errorCode, e.internalErrorCode);
    return std::string(call) + " failed: " + (text ? text : "unknown error") + code;
  }
};

std::vector<std::string> default_hd_library_names() {
  return {"libHD.so", "libHD.so.3.4", "libHD.so.3.4.0", "libHD.so.3", "/opt/OpenHaptics/Developer/lib/libHD.so"};
}

PhantomDevice::PhantomDevice(const std::string& library, const std::string& device_name) : api_(new Api) {
  std::vector<std::string> names;
  if (!library.empty()) {
    names.push_back(library);
  } else if (const char* env = std::getenv("KENKA_HD_LIBRARY"); env && *env) {
    names.push_back(env);
  } else {
    names = default_hd_library_names();
  }
  std::string tried;
  for (const std::string& n : names) {
    api_->lib = dlopen(n.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (api_->lib) {
      library_ = n;
      break;
    }
    const char* why = dlerror();
    tried += "\n  " + n + ": " + (why ? why : "not found");
  }
  if (!api_->lib)
    throw DeviceError("the OpenHaptics HD library could not be loaded; tried:" + tried +
                      "\nInstall OpenHaptics for Linux and the device's driver (3D Systems), or name the library "
                      "with --hd-library PATH (or KENKA_HD_LIBRARY). Without a device, use --device sim.");
  Api& a = *api_;
  a.bind(a.hdInitDevice, "hdInitDevice", library_);
  a.bind(a.hdDisableDevice, "hdDisableDevice", library_);
  a.bind(a.hdBeginFrame, "hdBeginFrame", library_);
  a.bind(a.hdEndFrame, "hdEndFrame", library_);
  a.bind(a.hdGetDoublev, "hdGetDoublev", library_);
  a.bind(a.hdGetIntegerv, "hdGetIntegerv", library_);
  a.bind(a.hdSetDoublev, "hdSetDoublev", library_);
  a.bind(a.hdGetString, "hdGetString", library_);
  a.bind(a.hdEnable, "hdEnable", library_);
  a.bind(a.hdDisable, "hdDisable", library_);
  a.bind(a.hdGetError, "hdGetError", library_);
  a.bind(a.hdGetErrorString, "hdGetErrorString", library_);
  a.bind(a.hdStartScheduler, "hdStartScheduler", library_);
  a.bind(a.hdStopScheduler, "hdStopScheduler", library_);
  a.bind(a.hdScheduleAsynchronous, "hdScheduleAsynchronous", library_);
  a.bind(a.hdUnschedule, "hdUnschedule", library_);
  a.bind(a.hdSetSchedulerRate, "hdSetSchedulerRate", library_);

  handle_ = a.hdInitDevice(device_name.empty() ? nullptr : device_name.c_str());
  if (std::string e = a.error("hdInitDevice"); !e.empty() || handle_ == HD_INVALID_HANDLE) {
    handle_ = HD_INVALID_HANDLE;
    throw DeviceError("no PHANTOM answered (" +
                      (device_name.empty() ? std::string("the default device") : device_name) +
                      "): " + (e.empty() ? "hdInitDevice returned no handle" : e) +
                      "\nIs it plugged in, powered and configured (Touch_Setup / PHANTOM Configuration)?");
  }
  const char* model = a.hdGetString(HD_DEVICE_MODEL_TYPE);
  model_ = std::string("PHANTOM ") + (model && *model ? model : "(model not reported)");
  double ws[6] = {0, 0, 0, 0, 0, 0}, stiffness_n_mm = 0, max_n = 0, continuous_n = 0;
  a.hdGetDoublev(HD_USABLE_WORKSPACE_DIMENSIONS, ws);
  a.hdGetDoublev(HD_NOMINAL_MAX_STIFFNESS, &stiffness_n_mm);
  a.hdGetDoublev(HD_NOMINAL_MAX_FORCE, &max_n);
  a.hdGetDoublev(HD_NOMINAL_MAX_CONTINUOUS_FORCE, &continuous_n);
  if (std::string e = a.error("reading the device's limits"); !e.empty()) throw DeviceError(e);
  // Usable workspace: min x, y, z then max x, y, z, millimetres in the HD frame.
  const double lo[3] = {ws[0], ws[1], ws[2]}, hi[3] = {ws[3], ws[4], ws[5]};
  centre_hd_mm_ = Vec3(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]));
  const double half_hd[3] = {0.5e-3 * (hi[0] - lo[0]), 0.5e-3 * (hi[1] - lo[1]), 0.5e-3 * (hi[2] - lo[2])};
  limits_.workspace_half_m = from_hd(half_hd).cwiseAbs();
  limits_.max_force_n = max_n;
  limits_.max_continuous_force_n = continuous_n > 0.0 ? continuous_n : max_n;
  limits_.max_stiffness_n_m = 1e3 * stiffness_n_mm;  // HD reports N/mm
  // The damping that makes the maker's stiffness Colgate's bound at the 1 kHz servo rate.
  limits_.damping_n_s_m = 0.5 * limits_.max_stiffness_n_m * 1e-3;
  if (!(limits_.max_continuous_force_n > 0.0) || !(limits_.workspace_half_m.minCoeff() > 0.0))
    throw DeviceError(model_ + " reported no usable workspace or force (workspace " + std::to_string(ws[0]) + ".." +
                      std::to_string(ws[3]) + " mm, continuous force " + std::to_string(continuous_n) + " N)");
}

PhantomDevice::~PhantomDevice() {
  stop();
  if (api_ && handle_ != HD_INVALID_HANDLE) api_->hdDisableDevice(handle_);
}

void PhantomDevice::start(ServoCallback servo) {
  stop();
  Api& a = *api_;
  servo_ = std::move(servo);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    meter_.reset();
    t0_s_ = -1.0;
  }
  // The order of OpenHaptics' own examples: force output on, the servo callback scheduled, the
  // scheduler's rate set, the scheduler started.
  a.hdEnable(HD_FORCE_OUTPUT);
  scheduled_ = a.hdScheduleAsynchronous(&PhantomDevice::servo_tick, this, HD_DEFAULT_SCHEDULER_PRIORITY);
  a.hdSetSchedulerRate(1000);
  a.hdStartScheduler();
  if (std::string e = a.error("starting the servo loop"); !e.empty()) {
    a.hdStopScheduler();
    a.hdUnschedule(scheduled_);
    a.hdDisable(HD_FORCE_OUTPUT);
    throw DeviceError(model_ + ": " + e);
  }
  running_ = true;
}

void PhantomDevice::stop() {
  if (!running_) return;
  Api& a = *api_;
  a.hdStopScheduler();
  a.hdUnschedule(scheduled_);
  // With the scheduler stopped no frame displays anything more; force output off besides.
  a.hdDisable(HD_FORCE_OUTPUT);
  running_ = false;
}

ServoStats PhantomDevice::servo_stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  ServoStats s = meter_.stats();
  s.realtime = true;
  s.realtime_note = "the HD scheduler's servo thread";
  return s;
}

std::string PhantomDevice::first_frame_error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return first_error_;
}

unsigned PhantomDevice::servo_tick(void* self) {
  return static_cast<PhantomDevice*>(self)->tick();
}

unsigned PhantomDevice::tick() {
  Api& a = *api_;
  const double t = now_s();
  double p[3] = {0, 0, 0}, v[3] = {0, 0, 0}, f[3] = {0, 0, 0};
  int buttons = 0;
  a.hdBeginFrame(handle_);
  a.hdGetDoublev(HD_CURRENT_POSITION, p);
  a.hdGetDoublev(HD_CURRENT_VELOCITY, v);
  a.hdGetIntegerv(HD_CURRENT_BUTTONS, &buttons);
  DeviceReading r;
  const double c[3] = {p[0] - centre_hd_mm_.x(), p[1] - centre_hd_mm_.y(), p[2] - centre_hd_mm_.z()};
  r.position_m = 1e-3 * from_hd(c);
  r.velocity_m_s = 1e-3 * from_hd(v);
  r.buttons = static_cast<std::uint32_t>(buttons);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (t0_s_ < 0.0) t0_s_ = t;
    r.t_s = t - t0_s_;
    meter_.tick(r.t_s);
  }
  Vec3 force = servo_ ? servo_(r) : Vec3::Zero();
  if (!force.allFinite()) force.setZero();
  to_hd(force, f);
  a.hdSetDoublev(HD_CURRENT_FORCE, f);
  a.hdEndFrame(handle_);
  if (std::string e = a.error("a servo frame"); !e.empty()) {
    if (frame_errors_.fetch_add(1) == 0) {
      std::lock_guard<std::mutex> lock(mutex_);
      first_error_ = e;
    }
  }
  return HD_CALLBACK_CONTINUE;
}

}  // namespace kenka::haptics
