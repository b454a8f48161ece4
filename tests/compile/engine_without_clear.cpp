// A backend whose engine has no clear(): Segmenter must stop the build with
// the engine contract's message naming the missing member and its signature.
#include "rgbdgmm/segmenter.hpp"

struct NoClearBackend {
    static constexpr const char* name = "no_clear";
    struct Options {};
    template <class P>
    class Engine {
    public:
        Engine(int width, int height, int depth_width, int depth_height, const Options&)
            : state_(rgbdgmm::State::for_policy<P>(width, height, depth_width, depth_height))
        {
        }
        void process(const rgbdgmm::FrameInputs&, const rgbdgmm::FrameParams&, rgbdgmm::Result&) {}
        const rgbdgmm::State& state() const { return state_; }
        void set_state(const rgbdgmm::State& s) { state_ = s; }

    private:
        rgbdgmm::State state_;
    };
};

int main()
{
    rgbdgmm::Segmenter<rgbdgmm::Policy<rgbdgmm::Mixtures<3>, rgbdgmm::ColourBgr8, rgbdgmm::NoDepth>, NoClearBackend> seg(4, 4);
    return seg.width();
}
