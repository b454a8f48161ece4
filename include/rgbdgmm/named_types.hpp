// rgbdgmm/named_types.hpp - what backend_list.hpp and fusion_list.hpp share:
// a compile-time list of types that each have a static `name` (backends,
// fusion rules), their names, and the choice of one by its run-time name.
// Any list template works: BackendList<...>, FusionRuleList<...>.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace rgbdgmm {

/// Stands for the type T in a generic lambda's argument: decltype(tag)::type.
template <class T>
struct type_tag {
    using type = T;
};

namespace detail {

/// The types' static names, in list order.
template <template <class...> class List, class... Ts>
std::vector<std::string> type_names(List<Ts...>)
{
    return {std::string(Ts::name)...};
}

/// "a, b, c": names for a message.
inline std::string names_text(const std::vector<std::string>& names, const char* separator)
{
    std::string text;
    for (const std::string& n : names) text += (text.empty() ? "" : separator) + n;
    return text;
}

template <template <class...> class List, class T, class... Rest>
T first_type(List<T, Rest...>);

/// f(type_tag<T>{}) for the first T of the list whose name is `name`;
/// std::invalid_argument(refusal) where none is.
template <class R, class F, template <class...> class List>
R with_named(const std::string&, F&, const std::string& refusal, List<>)
{
    throw std::invalid_argument(refusal);
}
template <class R, class F, template <class...> class List, class T, class... Rest>
R with_named(const std::string& name, F& f, const std::string& refusal, List<T, Rest...>)
{
    if (name == T::name) return f(type_tag<T>{});
    return with_named<R>(name, f, refusal, List<Rest...>{});
}

/// with_named<R> where R is what f returns for the list's first type. R is
/// deduced from the call in this body, never from a trailing
/// decltype(f(...)): clang 14 instantiates a generic lambda whose return type
/// is deduced inside such a decltype without marking the vtables of the class
/// templates it constructs, so their virtual members were left undefined at
/// link time (tests/test_any_segmenter.cpp links such a lambda).
template <class F, template <class...> class List, class T, class... Rest>
auto with_named_as_first(const std::string& name, F& f, const std::string& refusal, List<T, Rest...>)
{
    if (name == T::name) return f(type_tag<T>{});
    using R = decltype(f(type_tag<T>{}));
    return with_named<R>(name, f, refusal, List<Rest...>{});
}

}  // namespace detail
}  // namespace rgbdgmm
