// Large allocations on transparent huge pages. A volume of 10^6 particles holds gigabytes of
// per-particle arrays that the neighbour loops read out of order; with 4 KiB pages their page
// tables no longer stay in the caches and the loops wait on page walks (docs/performance.md,
// "Cost per particle-step as N grows": 18 % of an averaged step at 10^6 particles). Linux leaves
// huge pages to madvise(MADV_HUGEPAGE) by default, so the programs of this project (the CLI, the
// benchmarks, the tests) replace the global operator new: blocks of 4 MiB or more are 2 MiB
// aligned and advised; everything else goes to malloc as before. Every block is freed with free(),
// so the replaced operator delete needs to know nothing of the block. The contents, and so every
// result, are the same; only where the kernel maps them changes.
//
// The same programs fix glibc's mmap threshold at 1 MiB. By default glibc raises it to the size of
// the largest mapped block freed so far (up to 32 MiB), and from then on blocks below it come from
// the heap, whose freed pages stay resident and are reused piecemeal: the peak resident set then
// depended on the order of a run's allocations and frees. 20 periods of a 10^5-particle averaged
// run resumed at 0.53 s peaked at 350 to 530 MB from one run to the next; fixed, at 364 MB in
// every run (docs/performance.md).
#include <malloc.h>
#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kAdviseFrom = std::size_t{4} << 20;

std::size_t round_up(std::size_t bytes, std::size_t to) { return (bytes + to - 1) / to * to; }

constexpr int kMmapThreshold = 1 << 20;  // [bytes]
[[maybe_unused]] const int kMmapThresholdSet = mallopt(M_MMAP_THRESHOLD, kMmapThreshold);

void* allocate(std::size_t bytes, std::size_t alignment = 0) {
  void* p = nullptr;
  if (bytes >= kAdviseFrom) {
    const std::size_t rounded = round_up(bytes, kHugePage);  // whole huge pages
    if (posix_memalign(&p, alignment > kHugePage ? alignment : kHugePage, rounded) != 0) throw std::bad_alloc();
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without THP the block is an ordinary one
    return p;
  }
  if (alignment == 0) p = std::malloc(bytes == 0 ? 1 : bytes);
  else if (posix_memalign(&p, alignment < sizeof(void*) ? sizeof(void*) : alignment, bytes == 0 ? 1 : bytes) != 0) p = nullptr;
  if (p != nullptr) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t bytes) { return allocate(bytes); }
void* operator new[](std::size_t bytes) { return allocate(bytes); }
void* operator new(std::size_t bytes, const std::nothrow_t&) noexcept {
  try { return allocate(bytes); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t bytes, const std::nothrow_t&) noexcept {
  try { return allocate(bytes); } catch (...) { return nullptr; }
}
void* operator new(std::size_t bytes, std::align_val_t a) { return allocate(bytes, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t bytes, std::align_val_t a) { return allocate(bytes, static_cast<std::size_t>(a)); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
