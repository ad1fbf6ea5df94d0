/* A fake OpenHaptics HD library for the tests (issue #6): the entry points kenka's PHANTOM
 * backend loads, with the enum values of OpenHaptics' hdDefines.h. It records every call
 * (fake_hd_log), plays a scripted device (fake_hd_set_pose, or a slow circle when the scheduler
 * runs its own thread), keeps the last force it was asked to display, fails a named call on
 * request (fake_hd_fail, or FAKE_HD_FAIL=<call>), and counts what a real device would refuse:
 * frame calls outside a frame, a frame begun twice, calls before the device is initialised.
 *
 * The scheduler runs frames only when asked (fake_hd_run_frames), for tests that must be
 * deterministic, or, with FAKE_HD_THREAD=1, in its own thread at 1 kHz like the real one. */
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef unsigned int HHD;
typedef unsigned int HDenum;
typedef unsigned int HDerror;
typedef unsigned int HDCallbackCode;
typedef unsigned long HDSchedulerHandle;
typedef struct {
  HDerror errorCode;
  int internalErrorCode;
  HHD hHD;
} HDErrorInfo;
typedef HDCallbackCode (*HDSchedulerCallback)(void*);

#define HD_SUCCESS 0x0000
#define HD_INVALID_ENUM 0x0100
#define HD_INVALID_OPERATION 0x0102
#define HD_BAD_HANDLE 0x0104
#define HD_COMM_ERROR 0x0302
#define HD_ILLEGAL_BEGIN 0x0400
#define HD_ILLEGAL_END 0x0401
#define HD_CURRENT_BUTTONS 0x2000
#define HD_CURRENT_POSITION 0x2050
#define HD_CURRENT_VELOCITY 0x2051
#define HD_DEVICE_MODEL_TYPE 0x2501
#define HD_USABLE_WORKSPACE_DIMENSIONS 0x2551
#define HD_NOMINAL_MAX_STIFFNESS 0x2602
#define HD_NOMINAL_MAX_FORCE 0x2603
#define HD_NOMINAL_MAX_CONTINUOUS_FORCE 0x2604
#define HD_CURRENT_FORCE 0x2700
#define HD_FORCE_OUTPUT 0x4000
#define HD_INVALID_HANDLE 0xFFFFFFFFu
#define HD_CALLBACK_DONE 0
#define HD_CALLBACK_CONTINUE 1

static pthread_mutex_t g_mutex = PTHREAD_MUTEX_INITIALIZER;
static char g_log[1 << 20];
static size_t g_log_len;
static char g_fail[64];
static HDErrorInfo g_error;
static int g_inited, g_in_frame, g_force_enabled, g_scheduler_on, g_violations;
static long g_frames;
static double g_pos[3], g_vel[3], g_force[3];
static int g_buttons;
static HDSchedulerCallback g_cb;
static void* g_cb_data;
static pthread_t g_thread;
static int g_thread_on;
static volatile int g_thread_stop;

static void logf_(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
static void logf_(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  if (g_log_len < sizeof g_log - 128) {
    int n = vsnprintf(g_log + g_log_len, sizeof g_log - g_log_len - 1, fmt, ap);
    if (n > 0) g_log_len += (size_t)n;
    g_log[g_log_len++] = '\n';
    g_log[g_log_len] = 0;
  }
  va_end(ap);
}
static void set_error(HDerror e) {
  if (g_error.errorCode == HD_SUCCESS) {
    g_error.errorCode = e;
    g_error.internalErrorCode = 42;
    g_error.hHD = 1;
  }
}
static int failing(const char* call) {
  const char* env = getenv("FAKE_HD_FAIL");
  if ((g_fail[0] && strcmp(g_fail, call) == 0) || (env && strcmp(env, call) == 0)) {
    set_error(HD_COMM_ERROR);
    return 1;
  }
  return 0;
}
static void need_device(void) {
  if (!g_inited) ++g_violations, set_error(HD_BAD_HANDLE);
}

/* ---- test controls ---- */
void fake_hd_reset(void) {
  pthread_mutex_lock(&g_mutex);
  g_log_len = 0;
  g_log[0] = 0;
  g_fail[0] = 0;
  memset(&g_error, 0, sizeof g_error);
  g_inited = g_in_frame = g_force_enabled = g_scheduler_on = g_violations = 0;
  g_frames = 0;
  memset(g_pos, 0, sizeof g_pos);
  memset(g_vel, 0, sizeof g_vel);
  memset(g_force, 0, sizeof g_force);
  g_buttons = 0;
  g_cb = NULL;
  pthread_mutex_unlock(&g_mutex);
}
const char* fake_hd_log(void) {
  return g_log;
}
void fake_hd_fail(const char* call) {
  snprintf(g_fail, sizeof g_fail, "%s", call ? call : "");
}
int fake_hd_violations(void) {
  return g_violations;
}
long fake_hd_frames(void) {
  return g_frames;
}
int fake_hd_force_enabled(void) {
  return g_force_enabled;
}
void fake_hd_last_force(double out[3]) {
  memcpy(out, g_force, sizeof g_force);
}
void fake_hd_set_pose(const double pos_mm[3], const double vel_mm_s[3], int buttons) {
  pthread_mutex_lock(&g_mutex);
  memcpy(g_pos, pos_mm, sizeof g_pos);
  memcpy(g_vel, vel_mm_s, sizeof g_vel);
  g_buttons = buttons;
  pthread_mutex_unlock(&g_mutex);
}
/* Runs the scheduled callback n times (a frame each) in the caller's thread. */
int fake_hd_run_frames(int n) {
  int ran = 0;
  for (int i = 0; i < n && g_scheduler_on && g_cb; ++i, ++ran) {
    if (g_cb(g_cb_data) == HD_CALLBACK_DONE) {
      g_cb = NULL;
      break;
    }
  }
  return ran;
}

/* ---- the HD API ---- */
HHD hdInitDevice(const char* name) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdInitDevice(%s)", name ? name : "default");
  HHD h = HD_INVALID_HANDLE;
  if (!failing("hdInitDevice")) {
    g_inited = 1;
    h = 1;
  }
  pthread_mutex_unlock(&g_mutex);
  return h;
}
void hdDisableDevice(HHD h) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdDisableDevice(%u)", h);
  if (g_scheduler_on) ++g_violations; /* the scheduler must be stopped first */
  g_inited = 0;
  pthread_mutex_unlock(&g_mutex);
}
void hdMakeCurrentDevice(HHD h) {
  (void)h;
}
HHD hdGetCurrentDevice(void) {
  return 1;
}
void hdBeginFrame(HHD h) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdBeginFrame(%u)", h);
  need_device();
  if (g_in_frame) ++g_violations, set_error(HD_ILLEGAL_BEGIN);
  g_in_frame = 1;
  pthread_mutex_unlock(&g_mutex);
}
void hdEndFrame(HHD h) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdEndFrame(%u)", h);
  if (!g_in_frame) ++g_violations, set_error(HD_ILLEGAL_END);
  g_in_frame = 0;
  ++g_frames;
  pthread_mutex_unlock(&g_mutex);
}
void hdGetDoublev(HDenum p, double* v) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdGetDoublev(0x%04x)", p);
  need_device();
  switch (p) {
    case HD_CURRENT_POSITION:
      if (!g_in_frame) ++g_violations;
      memcpy(v, g_pos, sizeof g_pos);
      break;
    case HD_CURRENT_VELOCITY:
      if (!g_in_frame) ++g_violations;
      memcpy(v, g_vel, sizeof g_vel);
      break;
    case HD_USABLE_WORKSPACE_DIMENSIONS: {
      /* An Omni-sized box whose centre is not the origin: (0, 40, -15) mm. */
      const double ws[6] = {-80, -20, -50, 80, 100, 20};
      memcpy(v, ws, sizeof ws);
      break;
    }
    case HD_NOMINAL_MAX_STIFFNESS:
      v[0] = 1.02; /* N/mm */
      break;
    case HD_NOMINAL_MAX_FORCE:
      v[0] = 3.3;
      break;
    case HD_NOMINAL_MAX_CONTINUOUS_FORCE:
      v[0] = 0.88;
      break;
    default:
      set_error(HD_INVALID_ENUM);
  }
  failing("hdGetDoublev");
  pthread_mutex_unlock(&g_mutex);
}
void hdGetIntegerv(HDenum p, int* v) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdGetIntegerv(0x%04x)", p);
  need_device();
  if (p == HD_CURRENT_BUTTONS) {
    if (!g_in_frame) ++g_violations;
    v[0] = g_buttons;
  } else {
    set_error(HD_INVALID_ENUM);
  }
  pthread_mutex_unlock(&g_mutex);
}
void hdSetDoublev(HDenum p, const double* v) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdSetDoublev(0x%04x, %.4f, %.4f, %.4f)", p, v[0], v[1], v[2]);
  need_device();
  if (p == HD_CURRENT_FORCE) {
    if (!g_in_frame) ++g_violations;
    memcpy(g_force, v, sizeof g_force);
  } else {
    set_error(HD_INVALID_ENUM);
  }
  pthread_mutex_unlock(&g_mutex);
}
const char* hdGetString(HDenum p) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdGetString(0x%04x)", p);
  pthread_mutex_unlock(&g_mutex);
  return p == HD_DEVICE_MODEL_TYPE ? "Fake Omni" : "";
}
void hdEnable(HDenum c) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdEnable(0x%04x)", c);
  need_device();
  if (c == HD_FORCE_OUTPUT) g_force_enabled = 1;
  pthread_mutex_unlock(&g_mutex);
}
void hdDisable(HDenum c) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdDisable(0x%04x)", c);
  if (c == HD_FORCE_OUTPUT) g_force_enabled = 0;
  pthread_mutex_unlock(&g_mutex);
}
HDErrorInfo hdGetError(void) {
  pthread_mutex_lock(&g_mutex);
  HDErrorInfo e = g_error;
  memset(&g_error, 0, sizeof g_error);
  pthread_mutex_unlock(&g_mutex);
  return e;
}
const char* hdGetErrorString(HDerror e) {
  switch (e) {
    case HD_COMM_ERROR:
      return "Communication error";
    case HD_BAD_HANDLE:
      return "Invalid handle";
    case HD_ILLEGAL_BEGIN:
      return "Illegal begin frame";
    case HD_ILLEGAL_END:
      return "Illegal end frame";
    case HD_INVALID_ENUM:
      return "Invalid enum";
    default:
      return "Unknown error";
  }
}

static void* scheduler_thread(void* arg) {
  (void)arg;
  struct timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  double t = 0.0;
  while (!g_thread_stop) {
    /* A slow circle of 10 mm radius in the horizontal plane (HD x and z), 0.5 Hz. */
    const double w = 2.0 * 3.14159265358979 * 0.5;
    const double pos[3] = {10.0 * cos(w * t), 40.0, -15.0 + 10.0 * sin(w * t)};
    const double vel[3] = {-10.0 * w * sin(w * t), 0.0, 10.0 * w * cos(w * t)};
    fake_hd_set_pose(pos, vel, 0);
    if (g_cb && g_cb(g_cb_data) == HD_CALLBACK_DONE) g_cb = NULL;
    t += 1e-3;
    next.tv_nsec += 1000000;
    if (next.tv_nsec >= 1000000000) next.tv_nsec -= 1000000000, ++next.tv_sec;
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, NULL);
  }
  return NULL;
}

void hdStartScheduler(void) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdStartScheduler");
  need_device();
  if (!failing("hdStartScheduler")) g_scheduler_on = 1;
  pthread_mutex_unlock(&g_mutex);
  const char* th = getenv("FAKE_HD_THREAD");
  if (g_scheduler_on && th && th[0] == '1' && !g_thread_on) {
    g_thread_stop = 0;
    g_thread_on = pthread_create(&g_thread, NULL, scheduler_thread, NULL) == 0;
  }
}
void hdStopScheduler(void) {
  if (g_thread_on) {
    g_thread_stop = 1;
    pthread_join(g_thread, NULL);
    g_thread_on = 0;
  }
  pthread_mutex_lock(&g_mutex);
  logf_("hdStopScheduler");
  g_scheduler_on = 0;
  pthread_mutex_unlock(&g_mutex);
}
HDSchedulerHandle hdScheduleAsynchronous(HDSchedulerCallback cb, void* data, unsigned short priority) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdScheduleAsynchronous(%u)", (unsigned)priority);
  g_cb = cb;
  g_cb_data = data;
  pthread_mutex_unlock(&g_mutex);
  return 7;
}
void hdUnschedule(HDSchedulerHandle h) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdUnschedule(%lu)", h);
  if (h != 7) ++g_violations;
  g_cb = NULL;
  pthread_mutex_unlock(&g_mutex);
}
void hdSetSchedulerRate(unsigned long rate) {
  pthread_mutex_lock(&g_mutex);
  logf_("hdSetSchedulerRate(%lu)", rate);
  pthread_mutex_unlock(&g_mutex);
}
