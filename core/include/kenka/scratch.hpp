// Scratch a workspace owns for a unit of the core: buffers reused from call to call and caches
// of what depends only on the model. Its type is the unit's own, defined and freed in the
// unit's file and unseen outside it (each such unit declares `void free_scratch(T*)` beside the
// type's name); the unit makes it on first use. A copy is empty: scratch is not state, so a copy
// of its owner (a snapshot of a match) starts its own afresh and shares nothing.
#pragma once

#include <memory>

namespace kenka {

template <class T>
struct ScratchDelete {
  void operator()(T* p) const { free_scratch(p); }  // found beside T
};

template <class T>
class ScratchPtr {
 public:
  ScratchPtr() = default;
  ScratchPtr(const ScratchPtr&) noexcept {}
  ScratchPtr& operator=(const ScratchPtr&) noexcept { return *this; }
  ScratchPtr(ScratchPtr&&) noexcept = default;
  ScratchPtr& operator=(ScratchPtr&&) noexcept = default;
  ~ScratchPtr() = default;

  // Only in the unit whose type T is (there it is complete).
  T& get() {
    if (!p_) p_.reset(new T);
    return *p_;
  }
  bool made() const { return p_ != nullptr; }

 private:
  std::unique_ptr<T, ScratchDelete<T>> p_;
};

}  // namespace kenka
