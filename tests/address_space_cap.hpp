// A ceiling on the test process's address space (RLIMIT_AS) for the lifetime
// of one object: an allocation beyond it throws std::bad_alloc instead of
// committing gigabytes, so a reader that trusts a declared size fails its
// test quickly rather than exhausting the machine.
#pragma once

#include <sys/resource.h>
#include <unistd.h>

#include <cstddef>
#include <cstdio>

namespace rgbdgmm_test {

class AddressSpaceCap {
public:
    /// Allows `extra` bytes beyond what the process has mapped now.
    explicit AddressSpaceCap(std::size_t extra)
    {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
        (void)extra;  // sanitizers reserve terabytes of shadow memory
#else
        if (getrlimit(RLIMIT_AS, &old_) != 0) return;
        rlimit cap = old_;
        cap.rlim_cur = static_cast<rlim_t>(mapped_bytes() + extra);
        if (old_.rlim_cur != RLIM_INFINITY && cap.rlim_cur > old_.rlim_cur) return;
        active_ = setrlimit(RLIMIT_AS, &cap) == 0;
#endif
    }
    ~AddressSpaceCap()
    {
        if (active_) setrlimit(RLIMIT_AS, &old_);
    }
    AddressSpaceCap(const AddressSpaceCap&) = delete;
    AddressSpaceCap& operator=(const AddressSpaceCap&) = delete;
    bool active() const { return active_; }

private:
    /// The process's virtual size: the first field of /proc/self/statm, in pages.
    static std::size_t mapped_bytes()
    {
        unsigned long pages = 0;
        if (std::FILE* f = std::fopen("/proc/self/statm", "r")) {
            if (std::fscanf(f, "%lu", &pages) != 1) pages = 0;
            std::fclose(f);
        }
        return static_cast<std::size_t>(pages) * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
    }

    rlimit old_{};
    bool active_ = false;
};

}  // namespace rgbdgmm_test
