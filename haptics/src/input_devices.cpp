#include "kenka/haptics/input_devices.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace kenka::haptics {

DeviceLimits no_force_limits() {
  DeviceLimits l = omni_limits();  // the same reach as the Omni, so that --reach means the same
  l.max_force_n = 0.0;
  l.max_continuous_force_n = 0.0;
  l.max_stiffness_n_m = 0.0;
  l.damping_n_s_m = 0.0;
  return l;
}

namespace {
// A device without force: each 1 kHz tick reads what is waiting and hands the reading to the
// loop (for its input and its figures; there is no force to display). Normal priority.
void start_polling(ServoThread& thread, std::function<void()> poll, std::function<DeviceReading()> reading,
                   ServoCallback servo) {
  thread.start(
      [poll = std::move(poll), reading = std::move(reading), servo = std::move(servo)](double t_s) {
        poll();
        DeviceReading r = reading();
        r.t_s = t_s;
        servo(r);
      },
      1e-3, 0);
}
}  // namespace

// ---- gamepad ----

GamepadDevice::GamepadDevice(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK);
  if (fd_ < 0)
    throw DeviceError("cannot read the gamepad " + path + ": " + std::strerror(errno) +
                      (errno == ENOENT
                           ? " (is one plugged in? the joystick interface names them /dev/input/js0, js1, ...)"
                       : errno == EACCES ? " (add yourself to the 'input' group)"
                                         : ""));
}

GamepadDevice::~GamepadDevice() {
  stop();
  if (fd_ >= 0) ::close(fd_);
}

void GamepadDevice::apply(const JsEvent& e) {
  const std::uint8_t type = e.type & 0x7f;
  if (type == 1 && e.number < 32) {
    if (e.value)
      buttons_ |= 1u << e.number;
    else
      buttons_ &= ~(1u << e.number);
  } else if (type == 2 && e.number < 8) {
    axis_[e.number] = std::clamp(e.value / 32767.0, -1.0, 1.0);
  }
  const Vec3 half = no_force_limits().workspace_half_m;
  // Stick up (negative y) is forward; the right stick up (negative) raises the stylus.
  state_.position_m = Vec3(axis_[0] * half.x(), -axis_[1] * half.y(), -axis_[4] * half.z());
  state_.buttons = (buttons_ & 1u ? kButton1 : 0u) | (buttons_ & 2u ? kButton2 : 0u);
}

void GamepadDevice::poll() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (;;) {
    const ssize_t n = ::read(fd_, partial_ + partial_n_, sizeof(JsEvent) - partial_n_);
    if (n <= 0) return;  // nothing waiting (EAGAIN), or the end of a test's file
    partial_n_ += static_cast<std::size_t>(n);
    if (partial_n_ == sizeof(JsEvent)) {
      JsEvent e;
      std::memcpy(&e, partial_, sizeof e);
      partial_n_ = 0;
      apply(e);
    }
  }
}

DeviceReading GamepadDevice::reading() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

void GamepadDevice::start(ServoCallback servo) {
  start_polling(
      thread_, [this] { poll(); }, [this] { return reading(); }, std::move(servo));
}

// ---- keyboard ----

std::optional<Key> KeyDecoder::feed(char c) {
  if (escape_ == 1) {
    escape_ = c == '[' ? 2 : 0;
    return std::nullopt;
  }
  if (escape_ == 2) {
    escape_ = 0;
    switch (c) {
      case 'A':
        return Key::Up;
      case 'B':
        return Key::Down;
      case 'C':
        return Key::Right;
      case 'D':
        return Key::Left;
      default:
        return std::nullopt;
    }
  }
  switch (c) {
    case 27:
      escape_ = 1;
      return std::nullopt;
    case 'w':
      return Key::Raise;
    case 's':
      return Key::Lower;
    case 'o':
      return Key::ReelOut;
    case 'i':
      return Key::ReelIn;
    case ' ':
      return Key::StopReel;
    case 'c':
      return Key::Centre;
    case 'q':
      return Key::Quit;
    default:
      return std::nullopt;
  }
}

KeyboardDevice::KeyboardDevice(int fd) : fd_(fd) {
  if (::isatty(fd_)) {
    termios t{};
    static_assert(sizeof(termios) <= sizeof(saved_termios_), "termios fits");
    if (tcgetattr(fd_, &t) != 0) throw DeviceError(std::string("cannot set up the terminal: ") + std::strerror(errno));
    std::memcpy(saved_termios_, &t, sizeof t);
    t.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (tcsetattr(fd_, TCSANOW, &t) != 0)
      throw DeviceError(std::string("cannot set up the terminal: ") + std::strerror(errno));
    raw_ = true;
  }
  const int flags = ::fcntl(fd_, F_GETFL);
  if (flags >= 0) ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
}

KeyboardDevice::~KeyboardDevice() {
  stop();
}

void KeyboardDevice::stop() {
  thread_.stop();
  if (raw_) {
    termios t{};
    std::memcpy(&t, saved_termios_, sizeof t);
    tcsetattr(fd_, TCSANOW, &t);
    raw_ = false;
  }
}

void KeyboardDevice::apply(Key k) {
  const Vec3 half = no_force_limits().workspace_half_m;
  Vec3& p = state_.position_m;
  switch (k) {
    case Key::Left:
      p.x() -= kStep_m;
      break;
    case Key::Right:
      p.x() += kStep_m;
      break;
    case Key::Up:
      p.y() += kStep_m;
      break;
    case Key::Down:
      p.y() -= kStep_m;
      break;
    case Key::Raise:
      p.z() += kStep_m;
      break;
    case Key::Lower:
      p.z() -= kStep_m;
      break;
    case Key::ReelOut:
      state_.buttons = kButton1;
      break;
    case Key::ReelIn:
      state_.buttons = kButton2;
      break;
    case Key::StopReel:
      state_.buttons = 0;
      break;
    case Key::Centre:
      p.setZero();
      break;
    case Key::Quit:
      quit_.store(true);
      break;
  }
  p = p.cwiseMax(-half).cwiseMin(half);
}

void KeyboardDevice::poll() {
  std::lock_guard<std::mutex> lock(mutex_);
  char buf[64];
  for (;;) {
    const ssize_t n = ::read(fd_, buf, sizeof buf);
    if (n <= 0) return;
    for (ssize_t i = 0; i < n; ++i)
      if (const auto k = decoder_.feed(buf[i])) apply(*k);
  }
}

DeviceReading KeyboardDevice::reading() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

void KeyboardDevice::start(ServoCallback servo) {
  start_polling(
      thread_, [this] { poll(); }, [this] { return reading(); }, std::move(servo));
}

}  // namespace kenka::haptics
