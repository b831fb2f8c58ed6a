// The areagraph process's heap set-up (src/cli/heap_pages.hpp): after tuneHeap a grid-sized buffer comes from
// glibc's heap, inside a range advised as transparent huge pages.
#include "heap_pages.hpp"

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <gtest/gtest.h>
#include <mutex>
#include <sstream>
#include <string>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <thread>

namespace {

struct Mapping {
    bool found = false;
    std::string name;    ///< e.g. [heap]
    std::string vmFlags; ///< the VmFlags line's flags
};

/// The mapping of /proc/self/smaps that holds `addr`.
Mapping mappingOf(uintptr_t addr) {
    std::ifstream in("/proc/self/smaps");
    std::string line;
    Mapping m;
    bool inside = false;
    while (std::getline(in, line)) {
        unsigned long long lo = 0;
        unsigned long long hi = 0;
        char dash = 0;
        std::istringstream head(line);
        if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
            if (inside) {
                break;
            }
            inside = addr >= lo && addr < hi;
            if (inside) {
                m.found = true;
                std::string perms, offset, dev, inode;
                head >> perms >> offset >> dev >> inode;
                std::getline(head >> std::ws, m.name);
            }
        } else if (inside && line.rfind("VmFlags:", 0) == 0) {
            m.vmFlags = line.substr(8) + " ";
        }
    }
    return m;
}

bool thpOffered() {
    std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string modes;
    std::getline(in, modes);
    return modes.find("[never]") == std::string::npos && !modes.empty();
}

TEST(HeapPages, GridBufferComesFromAdvisedHeap) {
    ag::cli::tuneHeap();
    const size_t bytes = size_t{4} << 20; // a grid-sized buffer (1 MP of floats), under the 32 MiB mmap threshold
    void *buf = std::malloc(bytes);
    ASSERT_NE(buf, nullptr);
    // Its last byte: the advised range starts at the first 2 MiB boundary of the grown heap, so the first
    // buffer's first bytes may lie below it.
    const Mapping m = mappingOf(reinterpret_cast<uintptr_t>(buf) + bytes - 1);
    std::free(buf);
    ASSERT_TRUE(m.found);
    if (m.name != "[heap]") {
        GTEST_SKIP() << "the allocator is not glibc's heap here (a sanitizer's?): " << m.name;
    }
    if (!thpOffered()) {
        GTEST_SKIP() << "transparent huge pages are off on this system";
    }
    // " hg" = MADV_HUGEPAGE (proc(5)).
    EXPECT_NE(m.vmFlags.find(" hg "), std::string::npos) << "VmFlags:" << m.vmFlags;
}

// A TBB worker thread's buffers come from its own glibc arena, advised too once ArenaAdvisor observes the workers.
TEST(HeapPages, WorkerBufferComesFromAdvisedArena) {
    if (!ag::cli::kGlibcHeap) {
        GTEST_SKIP() << "a sanitizer's allocator serves malloc";
    }
    if (!thpOffered()) {
        GTEST_SKIP() << "transparent huge pages are off on this system";
    }
    const ag::cli::ArenaAdvisor advisor;
    const tbb::global_control twoThreads(tbb::global_control::max_allowed_parallelism, 2);
    const auto mainThread = std::this_thread::get_id();
    std::string flags;
    bool onWorker = false;
    // Enough tasks, each slow enough, that a worker takes some of them.
    tbb::parallel_for(0, 64, [&](int) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        if (std::this_thread::get_id() == mainThread) {
            return;
        }
        void *buf = std::malloc(size_t{1} << 20);
        const Mapping m = mappingOf(reinterpret_cast<uintptr_t>(buf) + (size_t{1} << 20) - 1);
        std::free(buf);
        static std::mutex mutex;
        const std::lock_guard<std::mutex> lock(mutex);
        onWorker = true;
        flags = m.vmFlags;
    });
    if (!onWorker) {
        GTEST_SKIP() << "no task ran on a worker thread";
    }
    EXPECT_NE(flags.find(" hg "), std::string::npos) << "VmFlags:" << flags;
}

} // namespace
