#pragma once
// A mutex with priority inheritance (PTHREAD_PRIO_INHERIT): a normal-priority thread holding it
// (e.g. a vision thread) runs at the priority of a SCHED_FIFO thread waiting for it (the control
// or a device reader thread), so a preempted holder cannot stall the real-time side (priority
// inversion). BasicLockable: use with std::lock_guard / std::unique_lock and
// std::condition_variable_any. Any thread.

#include <pthread.h>

namespace mtp {

/// pthread mutex with the priority-inheritance protocol.
class PriorityInheritanceMutex {
 public:
  PriorityInheritanceMutex() {
    pthread_mutexattr_t a;
    pthread_mutexattr_init(&a);
    pthread_mutexattr_setprotocol(&a, PTHREAD_PRIO_INHERIT);
    pthread_mutex_init(&m_, &a);
    pthread_mutexattr_destroy(&a);
  }
  ~PriorityInheritanceMutex() { pthread_mutex_destroy(&m_); }
  PriorityInheritanceMutex(const PriorityInheritanceMutex&) = delete;
  PriorityInheritanceMutex& operator=(const PriorityInheritanceMutex&) = delete;
  void lock() { pthread_mutex_lock(&m_); }
  bool try_lock() { return pthread_mutex_trylock(&m_) == 0; }
  void unlock() { pthread_mutex_unlock(&m_); }

 private:
  pthread_mutex_t m_;
};

}  // namespace mtp
