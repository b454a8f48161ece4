// rgbdgmm/backends/scalar.hpp - the reference backend: the host's stage
// functions (host/rows.hpp) over all rows, in order, on the calling thread.
// Every other backend is checked against it byte for byte.
#pragma once

#include "rgbdgmm/frame.hpp"
#include "rgbdgmm/host/rows.hpp"
#include "rgbdgmm/params.hpp"
#include "rgbdgmm/state.hpp"

namespace rgbdgmm {

// The engine's code depends on the lane count (host/rows.hpp).
inline namespace RGBDGMM_LANE_ABI {

/// Backend tag: the reference, single-threaded.
struct ScalarBackend {
    static constexpr const char* name = "scalar";
    struct Options {};

    template <class P>
    class Engine {
    public:
        Engine(int width, int height, int depth_width, int depth_height, const Options& = {})
            : state_(State::for_policy<P>(width, height, depth_width, depth_height)), height_(height)
        {
        }
        /// All stages, colour and depth on one grid.
        void process(const FrameInputs& in, const FrameParams& fp, Result& out)
        {
            host::mixture_rows<P>(state_, in, fp, out, 0, height_);
            output(in, fp, out, host::FusionDepth::own_grid);
        }
        /// Registered pipelines, in two halves around the registration: the
        /// mixtures (each on its own grid), then fusion in the colour grid,
        /// on the registered planes.
        void mixtures(const FrameInputs& in, const FrameParams& fp, Result& out)
        {
            if constexpr (P::has_colour) host::colour_rows<P>(state_, in, fp, out, 0, height_);
            if constexpr (P::depth_mixture) host::depth_rows<P>(state_, in, fp, out, 0, state_.depth.height);
        }
        void fuse(const FrameInputs& in, const FrameParams& fp, Result& out)
        {
            output(in, fp, out, host::FusionDepth::registered);
        }
        /// engine_contract.hpp: the rows as `streams` cameras' frames.
        void set_streams(int streams) { streams_ = streams; }
        const State& state() const { return state_; }
        void set_state(const State& s) { state_ = s; }
        void clear() { state_.clear(); }

    private:
        /// The final answer of each stream's rows: the per-pixel one, with
        /// its own frame's share, then the spatial stage.
        void output(const FrameInputs& in, const FrameParams& fp, Result& out, host::FusionDepth from)
        {
            const int rows = height_ / streams_;
            answer_.prepare(out, fp.spatial_radius > 0, 1);
            for (int y0 = 0; y0 < height_; y0 += rows)
                host::output_rows<P>(state_, in, out, from, host::frame_share<P>(state_, out, from, y0, y0 + rows), answer_,
                                     y0, y0 + rows);
            if (answer_.spatial())
                for (int y0 = 0; y0 < height_; y0 += rows)
                    host::spatial_rows<P>(answer_, out, fp, y0, y0 + rows, y0, y0 + rows, 0);
        }

        State state_;
        int height_;
        int streams_ = 1;
        host::Answer<P> answer_;
    };
};

}  // namespace RGBDGMM_LANE_ABI
}  // namespace rgbdgmm
