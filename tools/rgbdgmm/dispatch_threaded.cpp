// Every policy on the threaded backend (built when rgbdgmm::threaded exists).
#include "dispatch_impl.hpp"

#include <rgbdgmm/backends/threaded.hpp>

namespace rgbdgmm_tool {

std::unique_ptr<AnySegmenter> make_threaded(const SegmenterSpec& spec)
{
    rgbdgmm::ThreadedBackend::Options options;
    options.threads = spec.threads;
    return make_for_backend<rgbdgmm::ThreadedBackend>(spec, options);
}

}  // namespace rgbdgmm_tool
