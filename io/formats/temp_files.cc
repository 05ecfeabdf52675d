#include "io/formats/temp_files.h"

#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <mutex>

namespace handeye {
namespace {

constexpr int kSlots = 64;
constexpr size_t kMaxPath = 4096;
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

// state: 0 free, 1 being filled or emptied, 2 holds a path to remove.
struct Slot {
  std::atomic<int> state{0};
  char path[kMaxPath];
};
Slot g_slots[kSlots];

// Sections open (any thread), and a signal held back by one.
std::atomic<int> g_deferring{0};
volatile sig_atomic_t g_pending = 0;

void RemoveRegistered(int signal_number) {
  if (g_deferring.load() > 0) {
    // Another thread took it while a section runs: its end raises it.
    g_pending = signal_number;
    return;
  }
  for (Slot& slot : g_slots) {
    if (slot.state.load() == 2) ::unlink(slot.path);
  }
  // The default action, raised again: the signal ends the process once
  // this handler returns, as it would have without the handler.
  struct sigaction action {};
  action.sa_handler = SIG_DFL;
  sigemptyset(&action.sa_mask);
  ::sigaction(signal_number, &action, nullptr);
  ::raise(signal_number);
}

void InstallHandlersOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const int s : kSignals) {
      struct sigaction previous {};
      if (::sigaction(s, nullptr, &previous) != 0) continue;
      // Keep what the process chose: an ignored signal or its own handler.
      if (previous.sa_handler != SIG_DFL) continue;
      struct sigaction action {};
      action.sa_handler = RemoveRegistered;
      sigemptyset(&action.sa_mask);
      action.sa_flags = 0;
      ::sigaction(s, &action, nullptr);
    }
  });
}

}  // namespace

TempFileGuard::TempFileGuard(const std::string& path) {
  InstallHandlersOnce();
  if (path.size() >= kMaxPath) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_slots[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
    g_slots[i].state.store(2);
    slot_ = i;
    return;
  }
}

TempFileGuard::~TempFileGuard() { Release(); }

void TempFileGuard::Release() {
  if (slot_ < 0) return;
  g_slots[slot_].state.store(1);
  g_slots[slot_].path[0] = '\0';
  g_slots[slot_].state.store(0);
  slot_ = -1;
}

DeferInterrupts::DeferInterrupts() {
  InstallHandlersOnce();
  ++g_deferring;
  sigset_t block;
  sigemptyset(&block);
  for (const int s : kSignals) sigaddset(&block, s);
  ::pthread_sigmask(SIG_BLOCK, &block, &previous_);
}

DeferInterrupts::~DeferInterrupts() {
  const bool last = --g_deferring == 0;
  ::pthread_sigmask(SIG_SETMASK, &previous_, nullptr);  // delivers a blocked one
  if (last && g_pending != 0) {
    const int signal_number = g_pending;
    g_pending = 0;
    ::raise(signal_number);
  }
}

}  // namespace handeye
