// Kernel arguments that differ from stage_list.h (here the claim stage
// without its last parameter, the item count) must stop the build with
// set_stage_args' message: the host and the kernels cannot disagree.
#include "rgbdgmm/backends/opencl/stages.hpp"

int main()
{
    cl_mem target = nullptr, zbits = nullptr, zkey = nullptr, winner = nullptr;
    rgbdgmm::opencl::set_stage_args<rgbdgmm::opencl::stage::reg_claim_stage>(nullptr, target, zbits, zkey, winner);
    return 0;
}
