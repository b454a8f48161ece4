// rgbdgmm/engine_contract.hpp - what a backend gives the front end
// (segmenter.hpp), checked at compile time with a message per missing piece.
//
// A backend is a tag type:
//   struct MyBackend {
//       static constexpr const char* name = "mine";  // the tool's --backend, reports
//       struct Options { ... };                       // default-constructible; may be empty
//       template <class P> class Engine { ... };      // one model of policy P
//   };
// Engine<P>, required:
//   Engine(int width, int height, int depth_width, int depth_height, const Options& options);
//     the colour grid and the depth mixture's grid (the colour one unless the
//     depth foreground is registered); the model starts empty.
//   void process(const FrameInputs& in, const FrameParams& fp, Result& out);
//     one frame, every stage, colour and depth on one grid; out's planes are
//     allocated by the front end. Equal, byte for byte, to ScalarBackend.
//     The last stage is the spatial one (kernel/spatial.h) where
//     fp.spatial_radius > 0: fused_mask is then the vote over the per-pixel
//     answer, within each stream's rows.
//   const State& state() const;   (or State by value) the model after the last frame
//   void set_state(const State& s);  continue from s (already checked by the front end)
//   void clear();  forget the model: the next frame starts a new one
// The front end checks the frames and parameters, counts frames, restarts the
// model on a learning rate of 1 and derives each frame's constants
// (FrameParams); an engine does the per-pixel arithmetic (kernel/*.h) only.
//
// Optional, detected below (the front end uses them where present):
//   mixtures(in, fp, out) + fuse(in, fp, out): the frame in two halves, so that the
//     host can register the depth foreground in between (foreground order).
//   submit(in, fp), receive(out), in_flight(), full(), pipeline_depth():
//     frames in flight (Segmenter::submit / receive).
//   void process_registered(const FrameInputs& in, const FrameParams& fp,
//                           const Registration& reg, Result& out);
//     foreground order, the whole frame: colour mixture (colour grid), depth
//     mixture (depth grid, in.depth as given), the passes of
//     kernel/registration.h (scatter, claim, resolve with reg's crack fill;
//     arranged as the backend likes, to the same bits) into
//     out.registered_depth_mm / _mask / _margin, then fusion reading those
//     planes. Every plane of out, and the state, must equal what mixtures()
//     + Registration::run + fuse() give.
//   void process_raw_registered(const FrameInputs& in, const FrameParams& fp,
//                               const Registration& reg, Result& out);
//     raw-depth order: in.depth is in the depth grid; the engine registers it
//     (scatter + resolve_depth), turns the registered millimetres into the
//     policy's depth layout exactly as Segmenter's register_raw_depth() does
//     (the layout's from_mm, kernel/pixel.h), and runs
//     process() on the colour grid with that depth frame.
//   void set_streams(int streams);
//     the grid's rows are `streams` equal groups (height % streams == 0),
//     each the frame of a camera of its own (StreamBatch, stream_batch.hpp):
//     fusion's frame context (kernel/fusion.h) is then counted per group,
//     and each group's bytes equal those of an engine of its own. Called
//     once, before the first frame; without it, one group.
// The Segmenter passes the same Registration object (never an identity one)
// on every call, so an engine may keep what it derives from it (the lookup
// table on a device, scratch buffers). Without these members the host runs
// the scalar reference between the engine's own calls.
#pragma once

#include <type_traits>
#include <utility>

#include "frame.hpp"
#include "params.hpp"
#include "registration.hpp"
#include "state.hpp"

namespace rgbdgmm {

namespace detail {
/// Engines with frames in flight (Segmenter::submit / receive).
template <class E, class = void>
struct has_pipeline : std::false_type {};
template <class E>
struct has_pipeline<E, std::void_t<decltype(std::declval<E&>().submit(std::declval<const FrameInputs&>(),
                                                                       std::declval<const FrameParams&>())),
                                   decltype(std::declval<E&>().receive(std::declval<Result&>())),
                                   decltype(std::declval<const E&>().in_flight())>> : std::true_type {};

/// Engines that run the mixtures and the fusion as two calls, so that the
/// depth foreground can be registered in between.
template <class E, class = void>
struct has_split_stages : std::false_type {};
template <class E>
struct has_split_stages<E, std::void_t<decltype(std::declval<E&>().fuse(std::declval<const FrameInputs&>(),
                                                                         std::declval<const FrameParams&>(),
                                                                         std::declval<Result&>()))>>
    : std::true_type {};

/// Engines that run the foreground-order registration themselves.
template <class E, class = void>
struct has_registered_foreground : std::false_type {};
template <class E>
struct has_registered_foreground<
    E, std::void_t<decltype(std::declval<E&>().process_registered(
           std::declval<const FrameInputs&>(), std::declval<const FrameParams&>(), std::declval<const Registration&>(),
           std::declval<Result&>()))>> : std::true_type {};

/// Engines that register raw depth themselves (raw-depth order).
template <class E, class = void>
struct has_registered_raw : std::false_type {};
template <class E>
struct has_registered_raw<
    E, std::void_t<decltype(std::declval<E&>().process_raw_registered(
           std::declval<const FrameInputs&>(), std::declval<const FrameParams&>(), std::declval<const Registration&>(),
           std::declval<Result&>()))>> : std::true_type {};

/// Engines that run several cameras' frames stacked into one grid.
template <class E, class = void>
struct has_streams : std::false_type {};
template <class E>
struct has_streams<E, std::void_t<decltype(std::declval<E&>().set_streams(1))>> : std::true_type {};

// The required members, each detected on its own so that each gets its message.
template <class B, class = void>
struct has_backend_name : std::false_type {};
template <class B>
struct has_backend_name<B, std::enable_if_t<std::is_convertible_v<decltype(B::name), const char*>>> : std::true_type {};

template <class B, class = void>
struct has_backend_options : std::false_type {};
template <class B>
struct has_backend_options<B, std::enable_if_t<std::is_default_constructible_v<typename B::Options>>>
    : std::true_type {};

template <class P, class B, class = void>
struct has_engine : std::false_type {};
template <class P, class B>
struct has_engine<P, B, std::void_t<typename B::template Engine<P>>> : std::true_type {};

template <class E, class = void>
struct has_process : std::false_type {};
template <class E>
struct has_process<E, std::void_t<decltype(std::declval<E&>().process(
                          std::declval<const FrameInputs&>(), std::declval<const FrameParams&>(), std::declval<Result&>()))>>
    : std::true_type {};

template <class E, class = void>
struct has_state : std::false_type {};
template <class E>
struct has_state<E, std::enable_if_t<std::is_convertible_v<decltype(std::declval<const E&>().state()), const State&>>>
    : std::true_type {};

template <class E, class = void>
struct has_set_state : std::false_type {};
template <class E>
struct has_set_state<E, std::void_t<decltype(std::declval<E&>().set_state(std::declval<const State&>()))>>
    : std::true_type {};

template <class E, class = void>
struct has_clear : std::false_type {};
template <class E>
struct has_clear<E, std::void_t<decltype(std::declval<E&>().clear())>> : std::true_type {};

template <class E, class = void>
struct has_mixtures : std::false_type {};
template <class E>
struct has_mixtures<E, std::void_t<decltype(std::declval<E&>().mixtures(
                           std::declval<const FrameInputs&>(), std::declval<const FrameParams&>(), std::declval<Result&>()))>>
    : std::true_type {};
}  // namespace detail

/// The tag's own members: what BackendList needs to name a backend.
template <class Backend>
constexpr bool check_backend_tag()
{
    static_assert(detail::has_backend_name<Backend>::value,
                  "rgbdgmm engine contract: the backend tag has no `name`; expected "
                  "`static constexpr const char* name = \"...\";`");
    static_assert(detail::has_backend_options<Backend>::value,
                  "rgbdgmm engine contract: the backend tag has no default-constructible `Options`; expected "
                  "`struct Options { ... };` (empty when there is nothing to choose)");
    return detail::has_backend_name<Backend>::value && detail::has_backend_options<Backend>::value;
}

/// The whole contract for policy P; Segmenter<P, Backend> checks it. Each
/// missing piece stops the build with its own message.
template <class P, class Backend>
constexpr bool check_engine_contract()
{
    constexpr bool tag = check_backend_tag<Backend>();
    constexpr bool engine = detail::has_engine<P, Backend>::value;
    static_assert(engine, "rgbdgmm engine contract: the backend tag has no `Engine<P>`; expected "
                          "`template <class P> class Engine { ... };`");
    if constexpr (detail::has_backend_options<Backend>::value && engine) {
        using E = typename Backend::template Engine<P>;
        constexpr bool constructible =
            std::is_constructible_v<E, int, int, int, int, const typename Backend::Options&>;
        static_assert(constructible, "rgbdgmm engine contract: Engine<P> cannot be made from the sizes and options; "
                                     "expected `Engine(int width, int height, int depth_width, int depth_height, "
                                     "const Options& options)`");
        static_assert(detail::has_process<E>::value,
                      "rgbdgmm engine contract: Engine<P> has no process(); expected "
                      "`void process(const FrameInputs& in, const FrameParams& fp, Result& out)`");
        static_assert(detail::has_state<E>::value,
                      "rgbdgmm engine contract: Engine<P> has no state() const; expected "
                      "`const State& state() const` (or State by value)");
        static_assert(detail::has_set_state<E>::value,
                      "rgbdgmm engine contract: Engine<P> has no set_state(); expected `void set_state(const State& s)`");
        static_assert(detail::has_clear<E>::value,
                      "rgbdgmm engine contract: Engine<P> has no clear(); expected `void clear()`, which empties "
                      "the model");
        static_assert(!detail::has_split_stages<E>::value || detail::has_mixtures<E>::value,
                      "rgbdgmm engine contract: Engine<P> has fuse() but no mixtures(); the split stages expect both, "
                      "`void mixtures(const FrameInputs&, const FrameParams&, Result&)` and "
                      "`void fuse(const FrameInputs&, const FrameParams&, Result&)`");
        return tag && constructible && detail::has_process<E>::value && detail::has_state<E>::value &&
               detail::has_set_state<E>::value && detail::has_clear<E>::value;
    }
    return false;
}

}  // namespace rgbdgmm
