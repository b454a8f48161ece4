// Every policy on the scalar backend.
#include "dispatch_impl.hpp"

#include <rgbdgmm/backends/scalar.hpp>

namespace rgbdgmm_tool {

std::unique_ptr<AnySegmenter> make_scalar(const SegmenterSpec& spec)
{
    return make_for_backend<rgbdgmm::ScalarBackend>(spec, {});
}

}  // namespace rgbdgmm_tool
