#include "tests/support/alloc_guard.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {

struct Counters {
    std::atomic<std::uint64_t> malloc{0};
    std::atomic<std::uint64_t> calloc{0};
    std::atomic<std::uint64_t> realloc{0};
    std::atomic<std::uint64_t> aligned{0};
    std::atomic<std::uint64_t> operatorNew{0};
    std::atomic<std::uint64_t> hooked{0};
};

Counters& counters() noexcept {
    static Counters c;  // constant-initialised: safe before main and from inside malloc
    return c;
}

void bump(std::atomic<std::uint64_t>& c) noexcept { c.fetch_add(1, std::memory_order_relaxed); }

}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// Declared here: GCC ships the sanitizer runtime but not its public headers.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*onMalloc)(const volatile void*, std::size_t),
                                                         void (*onFree)(const volatile void*));

namespace {
void onMalloc(const volatile void*, std::size_t) { bump(counters().hooked); }
void onFree(const volatile void*) {}
struct InstallHooks {
    InstallHooks() { __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree); }
} installHooks;
}  // namespace

bool pickline::test::allocationCountsFromSanitizer() noexcept { return true; }

#else

// glibc's own entry points, which the interposed functions forward to.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

extern "C" {

void* malloc(std::size_t size) {
    bump(counters().malloc);
    return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
    bump(counters().calloc);
    return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
    bump(counters().realloc);
    return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
void* aligned_alloc(std::size_t alignment, std::size_t size) {
    bump(counters().aligned);
    return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
    bump(counters().aligned);
    return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
    bump(counters().aligned);
    if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) {
        return EINVAL;
    }
    void* p = __libc_memalign(alignment, size);
    if (p == nullptr) {
        return ENOMEM;
    }
    *out = p;
    return 0;
}
void* valloc(std::size_t size) {
    bump(counters().aligned);
    return __libc_memalign(4096, size);
}

}  // extern "C"

namespace {

void* newBytes(std::size_t size) {
    bump(counters().operatorNew);
    void* p = __libc_malloc(size == 0 ? 1 : size);
    if (p == nullptr) {
        throw std::bad_alloc();
    }
    return p;
}
void* newAligned(std::size_t size, std::align_val_t alignment) {
    bump(counters().operatorNew);
    void* p = __libc_memalign(static_cast<std::size_t>(alignment), size == 0 ? 1 : size);
    if (p == nullptr) {
        throw std::bad_alloc();
    }
    return p;
}
void* newNoThrow(std::size_t size) noexcept {
    bump(counters().operatorNew);
    return __libc_malloc(size == 0 ? 1 : size);
}
void* newAlignedNoThrow(std::size_t size, std::align_val_t alignment) noexcept {
    bump(counters().operatorNew);
    return __libc_memalign(static_cast<std::size_t>(alignment), size == 0 ? 1 : size);
}

}  // namespace

void* operator new(std::size_t size) { return newBytes(size); }
void* operator new[](std::size_t size) { return newBytes(size); }
void* operator new(std::size_t size, std::align_val_t a) { return newAligned(size, a); }
void* operator new[](std::size_t size, std::align_val_t a) { return newAligned(size, a); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return newNoThrow(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return newNoThrow(size); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
    return newAlignedNoThrow(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
    return newAlignedNoThrow(size, a);
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }

bool pickline::test::allocationCountsFromSanitizer() noexcept { return false; }

#endif

namespace pickline::test {

namespace {
AllocationCounts snapshot() noexcept {
    const Counters& c = counters();
    AllocationCounts s;
    s.malloc = c.malloc.load(std::memory_order_relaxed);
    s.calloc = c.calloc.load(std::memory_order_relaxed);
    s.realloc = c.realloc.load(std::memory_order_relaxed);
    s.aligned = c.aligned.load(std::memory_order_relaxed);
    s.operatorNew = c.operatorNew.load(std::memory_order_relaxed);
    s.hooked = c.hooked.load(std::memory_order_relaxed);
    return s;
}
}  // namespace

AllocationGuard::AllocationGuard() noexcept : start_(snapshot()) {}

void AllocationGuard::restart() noexcept { start_ = snapshot(); }

AllocationCounts AllocationGuard::counts() const noexcept {
    const AllocationCounts now = snapshot();
    AllocationCounts d;
    d.malloc = now.malloc - start_.malloc;
    d.calloc = now.calloc - start_.calloc;
    d.realloc = now.realloc - start_.realloc;
    d.aligned = now.aligned - start_.aligned;
    d.operatorNew = now.operatorNew - start_.operatorNew;
    d.hooked = now.hooked - start_.hooked;
    return d;
}

}  // namespace pickline::test
