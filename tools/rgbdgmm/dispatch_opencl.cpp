// Every policy on the OpenCL backend (built when rgbdgmm::opencl exists).
#include "dispatch_impl.hpp"

#include <rgbdgmm/backends/opencl.hpp>

namespace rgbdgmm_tool {

std::unique_ptr<AnySegmenter> make_opencl(const SegmenterSpec& spec)
{
    return make_for_backend<rgbdgmm::OpenCLBackend>(spec, {});
}

}  // namespace rgbdgmm_tool
