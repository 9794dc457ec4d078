#include "thread_allocation_counter.h"

#include <dirent.h>
#include <pthread.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

namespace {

// One slot per thread that ever allocated; registration itself never allocates.
struct Slot {
  std::atomic<pthread_t> thread{};
  std::atomic<long> count{0};
};
std::array<Slot, 512> g_slots;
std::atomic<int> g_used{0};
thread_local Slot* t_slot = nullptr;

void* Counted(std::size_t size, std::size_t align) {
  if (t_slot == nullptr) {
    const int i = g_used.fetch_add(1);
    if (i < static_cast<int>(g_slots.size())) {
      t_slot = &g_slots[static_cast<std::size_t>(i)];
      t_slot->thread.store(pthread_self());
    }
  }
  if (t_slot != nullptr) t_slot->count.fetch_add(1, std::memory_order_relaxed);
  const std::size_t bytes = size == 0 ? 1 : size;
  void* p = align <= alignof(std::max_align_t)
                ? std::malloc(bytes)
                : std::aligned_alloc(align, (bytes + align - 1) / align * align);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

bool ThreadNamed(const char* name) { return adcs::rigtest::ThreadsNamed(name) > 0; }

}  // namespace

void* operator new(std::size_t size) { return Counted(size, 0); }
void* operator new[](std::size_t size) { return Counted(size, 0); }
void* operator new(std::size_t size, std::align_val_t a) { return Counted(size, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t size, std::align_val_t a) { return Counted(size, static_cast<std::size_t>(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace adcs::rigtest {

long AllocationsOfThread(const char* name) {
  if (!ThreadNamed(name)) return -1;
  long total = 0;
  const int used = std::min(g_used.load(), static_cast<int>(g_slots.size()));
  for (int i = 0; i < used; ++i) {
    Slot& s = g_slots[static_cast<std::size_t>(i)];
    char comm[32] = {};
    // A slot of an exited thread may name a reused id; only live threads answer here.
    if (pthread_getname_np(s.thread.load(), comm, sizeof(comm)) == 0 && std::strcmp(comm, name) == 0) {
      total += s.count.load();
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
