// rgbdgmm/exclusive_use.hpp - one thread at a time on one object. Segmenter
// and StreamBatch keep no lock (a frame would pay for it, and one caller per
// camera is the normal use); instead a call that finds another call of the
// same object still running throws std::logic_error at once, before touching
// anything, instead of racing on the model (a lost frame, a hang in the
// worker pool, a crash in the device queue). Distinct objects are
// independent and may run on as many threads as there are objects.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace rgbdgmm::detail {

class ExclusiveUse {
public:
    ExclusiveUse() = default;
    // A copy or move is a new object: nothing of it is in use.
    ExclusiveUse(const ExclusiveUse&) noexcept {}
    ExclusiveUse& operator=(const ExclusiveUse&) noexcept { return *this; }

    /// Held for the length of one call; see enter().
    class Held {
    public:
        explicit Held(const ExclusiveUse& owner) : owner_(owner) {}
        Held(const Held&) = delete;
        Held& operator=(const Held&) = delete;
        ~Held() { owner_.busy_.store(false, std::memory_order_release); }

    private:
        const ExclusiveUse& owner_;
    };

    /// Marks the object in use until the returned Held ends; throws
    /// std::logic_error naming `object` and `call` when another call is in.
    [[nodiscard]] Held enter(const char* object, const char* call) const
    {
        if (busy_.exchange(true, std::memory_order_acquire))
            throw std::logic_error(std::string("rgbdgmm: ") + object + "::" + call +
                                   " called while another call on the same " + object +
                                   " is running (from another thread); one " + object +
                                   " takes one call at a time: serialise the calls, or give each thread its own");
        return Held(*this);
    }

private:
    mutable std::atomic<bool> busy_{false};
};

}  // namespace rgbdgmm::detail
