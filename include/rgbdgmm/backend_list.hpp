// rgbdgmm/backend_list.hpp - a compile-time list of backend tags, and the two
// things done with one: visit every backend, or pick one by its run-time name.
//
//   #include <rgbdgmm/backends/all.hpp>  // generated: BuiltBackends, what this build has
//
//   rgbdgmm::for_each_backend<rgbdgmm::BuiltBackends>([&](auto tag) {
//       using Backend = typename decltype(tag)::type;
//       rgbdgmm::Segmenter<P, Backend> seg(w, h);  ...
//   });
//   auto seg = rgbdgmm::with_backend<rgbdgmm::BuiltBackends>(name, [&](auto tag) { ... });
//
// A backend is listed once, by its CMake line (cmake/backends.cmake); code
// that names every backend by hand is what this replaces.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "engine_contract.hpp"
#include "named_types.hpp"

namespace rgbdgmm {

/// Stands for the backend B in a generic lambda's argument: decltype(tag)::type.
template <class B>
using backend_tag = type_tag<B>;

template <class... Backends>
struct BackendList {
    static_assert((check_backend_tag<Backends>() && ...), "rgbdgmm::BackendList: see the engine contract message above");
    static constexpr std::size_t size = sizeof...(Backends);
};

template <class... Backends, class F>
void for_each_backend(BackendList<Backends...>, F&& f)
{
    (f(backend_tag<Backends>{}), ...);
}

/// Calls f(backend_tag<B>{}) for each backend B of List, in list order.
template <class List, class F>
void for_each_backend(F&& f)
{
    for_each_backend(List{}, f);
}

/// The backends' names (their tags' static `name`), in list order.
template <class List>
std::vector<std::string> backend_names()
{
    return detail::type_names(List{});
}

/// "a, b, c": the names for a message.
template <class List>
std::string backend_names_text(const char* separator = ", ")
{
    return detail::names_text(backend_names<List>(), separator);
}

template <class List>
bool has_backend(const std::string& name)
{
    for (const std::string& n : backend_names<List>())
        if (n == name) return true;
    return false;
}

/// Whether Backend::Options has a thread count (`threads`, 0 = all hardware
/// threads), which a program may set from its own option.
template <class Backend, class = void>
struct has_thread_count : std::false_type {};
template <class Backend>
struct has_thread_count<Backend, std::void_t<decltype(std::declval<typename Backend::Options&>().threads = 0)>>
    : std::true_type {};

/// The first backend of List: BuiltBackends' reference.
template <class List>
using first_backend = decltype(detail::first_type(List{}));

/// Returns f(backend_tag<B>{}) for the backend B of List named `name` (every
/// backend's f must return the same type); throws std::invalid_argument
/// naming the backends of List where none is called so.
template <class List, class F>
auto with_backend(const std::string& name, F&& f)
{
    return detail::with_named_as_first(name, f,
                                       "rgbdgmm: no backend named '" + name + "'; the backends built are " +
                                           backend_names_text<List>(),
                                       List{});
}

}  // namespace rgbdgmm
