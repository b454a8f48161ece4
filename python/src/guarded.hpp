// python/src/guarded.hpp - one subtractor shared by Python threads.
//
// The subtractors release the GIL while they work, so two Python threads may
// call one object at once; the model is not safe for that (the engines keep
// per-frame buffers, a size change replaces the model). Guarded<T> holds the
// object with a mutex, and every method the module binds runs its C++ part
// through with(): the GIL released first, then the object's mutex taken.
// Calls on one object are thus serialised in the order they get the mutex,
// calls on different objects run in parallel, and no thread ever waits for
// a mutex while holding the GIL (so the two locks cannot deadlock).
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <mutex>
#include <type_traits>
#include <utility>

namespace rgbdgmm_python {

template <class T>
class Guarded {
public:
    explicit Guarded(std::shared_ptr<T> object) : object_(std::move(object)) {}

    /// f(T&) under the object's mutex, the GIL released: f must not touch
    /// Python objects. Returns f's result by value (a reference into the
    /// object would outlive the lock), made before the mutex is released.
    template <class F>
    auto with(F&& f) -> std::decay_t<std::invoke_result_t<F, T&>>
    {
        pybind11::gil_scoped_release unlocked;
        std::lock_guard<std::mutex> lock(mutex_);
        return std::forward<F>(f)(*object_);
    }

private:
    std::shared_ptr<T> object_;
    std::mutex mutex_;
};

/// A method of T (or of a base B of T) as a function of Guarded<T>: the
/// arguments are taken by value (converted with the GIL held, so no other
/// thread can change them while the method runs), the result returned by value.
template <class T, class B, class R, class... A>
auto locked(R (B::*method)(A...))
{
    return [method](Guarded<T>& g, std::decay_t<A>... a) {
        return g.with([&](T& s) -> std::decay_t<R> { return (s.*method)(a...); });
    };
}

template <class T, class B, class R, class... A>
auto locked(R (B::*method)(A...) const)
{
    return [method](Guarded<T>& g, std::decay_t<A>... a) {
        return g.with([&](T& s) -> std::decay_t<R> { return (s.*method)(a...); });
    };
}

}  // namespace rgbdgmm_python
