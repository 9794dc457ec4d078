#include "allocation_counter.h"

#include <dirent.h>
#include <pthread.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include "thread_allocation_counter.h"

namespace {

// One slot per thread that ever allocated or locked; registering one never allocates.
struct Slot {
  std::atomic<pthread_t> thread{};
  std::atomic<long> allocations{0};
  std::atomic<long> locks{0};
};
std::array<Slot, 1024> g_slots;
std::atomic<int> g_used{0};
__attribute__((tls_model("initial-exec"))) thread_local Slot* t_slot = nullptr;
std::atomic<int> g_armed{0};
std::atomic<long> g_allocations{0};
// The hooks touch thread-local storage only once the program's own initialisers run (the
// dynamic loader calls malloc before that).
std::atomic<bool> g_ready{false};
[[maybe_unused]] const bool g_set_ready = (g_ready.store(true), true);

Slot* ThisSlot() {
  if (!g_ready.load(std::memory_order_relaxed)) return nullptr;
  if (t_slot == nullptr) {
    const int i = g_used.fetch_add(1);
    if (i >= static_cast<int>(g_slots.size())) return nullptr;
    t_slot = &g_slots[static_cast<std::size_t>(i)];
    t_slot->thread.store(pthread_self());
  }
  return t_slot;
}

void CountAllocation() {
  if (Slot* s = ThisSlot()) s->allocations.fetch_add(1, std::memory_order_relaxed);
  if (g_armed.load(std::memory_order_relaxed) > 0) {
    g_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
namespace {
void* RawAlloc(std::size_t bytes) { return std::malloc(bytes); }
void* RawAligned(std::size_t align, std::size_t bytes) { return std::aligned_alloc(align, bytes); }
}  // namespace
#else
// glibc's own allocator and mutex entry points, under their internal names.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* __libc_memalign(std::size_t, std::size_t);
// glibc exports these two only as compat versions (no default version to link against).
extern "C" int RealMutexLock(pthread_mutex_t*);
extern "C" int RealMutexTrylock(pthread_mutex_t*);
__asm__(".symver RealMutexLock,__pthread_mutex_lock@GLIBC_2.2.5");
__asm__(".symver RealMutexTrylock,__pthread_mutex_trylock@GLIBC_2.2.5");

namespace {
void* RawAlloc(std::size_t bytes) { return __libc_malloc(bytes); }
void* RawAligned(std::size_t align, std::size_t bytes) { return __libc_memalign(align, bytes); }
void CountLock() {
  if (Slot* s = ThisSlot()) s->locks.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  CountAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  CountAllocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  CountAllocation();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) {
  CountAllocation();
  return __libc_memalign(align, size);
}
void* memalign(std::size_t align, std::size_t size) {
  CountAllocation();
  return __libc_memalign(align, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) {
  if (align < sizeof(void*) || (align & (align - 1)) != 0) return EINVAL;
  CountAllocation();
  void* p = __libc_memalign(align, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
int pthread_mutex_lock(pthread_mutex_t* m) {
  CountLock();
  return RealMutexLock(m);
}
int pthread_mutex_trylock(pthread_mutex_t* m) {
  CountLock();
  return RealMutexTrylock(m);
}
}  // extern "C"
#endif

namespace {
void* CountedNew(std::size_t size, std::size_t align) {
  CountAllocation();
  const std::size_t bytes = size == 0 ? 1 : size;
  void* p = align <= alignof(std::max_align_t)
                ? RawAlloc(bytes)
                : RawAligned(align, (bytes + align - 1) / align * align);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t size) { return CountedNew(size, 0); }
void* operator new[](std::size_t size) { return CountedNew(size, 0); }
void* operator new(std::size_t size, std::align_val_t a) {
  return CountedNew(size, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return CountedNew(size, static_cast<std::size_t>(a));
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try { return CountedNew(size, 0); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try { return CountedNew(size, 0); } catch (...) { return nullptr; }
}
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  try { return CountedNew(size, static_cast<std::size_t>(a)); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  try { return CountedNew(size, static_cast<std::size_t>(a)); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace adcs::test_support {

AllocationCounter::AllocationCounter() : start_(g_allocations.load()) { g_armed.fetch_add(1); }
AllocationCounter::~AllocationCounter() { g_armed.fetch_sub(1); }
long AllocationCounter::count() const { return g_allocations.load() - start_; }

ThisThreadCounter::ThisThreadCounter() {
  const Slot* s = ThisSlot();
  allocations_start_ = s != nullptr ? s->allocations.load() : 0;
  locks_start_ = s != nullptr ? s->locks.load() : 0;
}
long ThisThreadCounter::allocations() const {
  const Slot* s = ThisSlot();
  return s != nullptr ? s->allocations.load() - allocations_start_ : 0;
}
long ThisThreadCounter::mutex_locks() const {
  const Slot* s = ThisSlot();
  return s != nullptr ? s->locks.load() - locks_start_ : 0;
}

}  // namespace adcs::test_support

namespace adcs::rigtest {

long AllocationsOfThread(const char* name) {
  if (ThreadsNamed(name) == 0) return -1;
  long total = 0;
  const int used = std::min(g_used.load(), static_cast<int>(g_slots.size()));
  for (int i = 0; i < used; ++i) {
    Slot& s = g_slots[static_cast<std::size_t>(i)];
    char comm[32] = {};
    // A slot of an exited thread may name a reused id; only live threads answer here.
    if (pthread_getname_np(s.thread.load(), comm, sizeof(comm)) == 0 &&
        std::strcmp(comm, name) == 0) {
      total += s.allocations.load();
    }
  }
  return total;
}

int ThreadsNamed(const char* name) {
  DIR* dir = opendir("/proc/self/task");
  if (dir == nullptr) return 0;
  int n = 0;
  while (const dirent* e = readdir(dir)) {
    char path[300];
    std::snprintf(path, sizeof(path), "/proc/self/task/%s/comm", e->d_name);
    if (FILE* f = std::fopen(path, "r")) {
      char comm[32] = {};
      if (std::fgets(comm, sizeof(comm), f) != nullptr) {
        comm[std::strcspn(comm, "\n")] = '\0';
        n += std::strcmp(comm, name) == 0 ? 1 : 0;
      }
      std::fclose(f);
    }
  }
  closedir(dir);
  return n;
}

}  // namespace adcs::rigtest
