// How the areagraph process sets up glibc's heap before any work (main calls tuneHeap first thing).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <malloc.h>
#include <sys/mman.h>
#include <tbb/task_scheduler_observer.h>
#include <unistd.h>

namespace ag::cli {

/// The address space the heap is grown by at once and backed by transparent huge pages [bytes].
inline constexpr size_t kHugeHeapBytes = size_t{256} << 20;

/// glibc's arena heaps (the memory of threads other than the main one): 64 MiB each, aligned to their size
/// (HEAP_MAX_SIZE on 64-bit systems), reserved at once and made accessible as they grow.
inline constexpr uintptr_t kArenaHeapBytes = uintptr_t{64} << 20;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kGlibcHeap = false; // the sanitizer's allocator serves malloc
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
inline constexpr bool kGlibcHeap = false;
#else
inline constexpr bool kGlibcHeap = true;
#endif
#else
inline constexpr bool kGlibcHeap = true;
#endif

/// Advises the arena heap the calling thread allocates from as transparent huge pages, as tuneHeap does for the
/// main heap (nothing on the main thread, whose memory is the main heap, below the program break).
inline void adviseThreadArena() {
    if (!kGlibcHeap) {
        return;
    }
    void *p = std::malloc(64);
    const auto at = reinterpret_cast<uintptr_t>(p);
    const auto brk = reinterpret_cast<uintptr_t>(sbrk(0));
    std::free(p);
    if (p != nullptr && at > brk) {
        madvise(reinterpret_cast<void *>(at & ~(kArenaHeapBytes - 1)), kArenaHeapBytes, MADV_HUGEPAGE);
    }
}

/// Calls adviseThreadArena on every TBB worker thread as it starts working (the planning stage, the figures and
/// the pipeline's parallel parts run there). Keep one alive for the process (main does). Under a sanitizer's
/// allocator there is nothing to advise, and it does not observe: TBB keeps the observer's bookkeeping until the
/// scheduler ends, after main, which LeakSanitizer reports as a leak.
class ArenaAdvisor : public tbb::task_scheduler_observer {
  public:
    ArenaAdvisor() {
        if (kGlibcHeap) {
            observe(true);
        }
    }
    ~ArenaAdvisor() override {
        if (kGlibcHeap) {
            observe(false);
        }
    }
    ArenaAdvisor(const ArenaAdvisor &) = delete;
    ArenaAdvisor &operator=(const ArenaAdvisor &) = delete;
    void on_scheduler_entry(bool worker) override {
        if (worker) {
            adviseThreadArena();
        }
    }
};

/// Sets up the heap for grid-sized buffers.
/// - The stages allocate and free many buffers of a few MB. glibc serves those above its mmap threshold (128 KiB at
///   first) with fresh mappings and unmaps them when freed, so every buffer costs a page fault per 4 KiB touched,
///   which on this kind of virtual machine was a tenth of a run's time (perf: kernel page-fault handling). Up to
///   32 MiB (glibc's largest threshold) they come from the heap, and freed memory is kept for the next buffer:
///   the default run on lab_d_scan 258 -> 223 ms (pipeline 130 -> 106 ms), peak memory about the same.
/// - Memory the heap touches for the first time still costs a fault per 4 KiB (about 14000 in a default run on
///   the hospital map). So the heap is grown once by kHugeHeapBytes (address space only: memory is given as it is
///   touched) and that range is advised as transparent huge pages (MADV_HUGEPAGE: used where
///   /sys/kernel/mm/transparent_hugepage/enabled is `madvise` or `always`, ignored where it is `never`): one fault
///   per 2 MiB, about 2000 in that run. Threads other than the main one allocate from glibc's arenas of their
///   own (one arena for all was slower: the threads wait for its lock); ArenaAdvisor advises those.
/// Under a sanitizer's allocator the heap is not glibc's and nothing is changed.
inline void tuneHeap() {
    if (!kGlibcHeap) {
        return;
    }
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    constexpr uintptr_t kHugePage = uintptr_t{2} << 20;
    mallopt(M_TOP_PAD, static_cast<int>(kHugeHeapBytes));
    void *grow = std::malloc(size_t{1} << 20); // below the mmap threshold: the heap grows by it and the pad
    const auto lo = reinterpret_cast<uintptr_t>(grow);
    const auto hi = reinterpret_cast<uintptr_t>(sbrk(0));
    std::free(grow); // stays in the heap's top (below M_TRIM_THRESHOLD) for the next buffers
    mallopt(M_TOP_PAD, 16 << 20);
    const uintptr_t begin = (lo + kHugePage - 1) & ~(kHugePage - 1);
    // Only a range of glibc's heap just grown: [the block, the program break), at most the pad and the block long.
    if (grow != nullptr && hi > begin + kHugePage && hi - lo <= kHugeHeapBytes + (size_t{4} << 20)) {
        madvise(reinterpret_cast<void *>(begin), (hi - begin) & ~(kHugePage - 1), MADV_HUGEPAGE); // advice only
    }
}

} // namespace ag::cli
