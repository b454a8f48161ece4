# cmake --install of the build tree into a scratch prefix, then the module
# imported from <prefix>/RGBDGMM_PYTHON_INSTALL_DIR by the interpreter it is built for.
#   cmake -DRGBDGMM_BUILD=<build dir> -DPYTHON=<interpreter> -DPACKAGES=<dir under the prefix>
#         -DSCRATCH=<dir> -P installed.cmake
file(REMOVE_RECURSE "${SCRATCH}")
include(${CMAKE_CURRENT_LIST_DIR}/../../tests/step.cmake)
step(${CMAKE_COMMAND} --install "${RGBDGMM_BUILD}" --prefix "${SCRATCH}/prefix")
set(packages "${SCRATCH}/prefix/${PACKAGES}")
set(ENV{PYTHONPATH} "${packages}")
step("${PYTHON}" -c "import pathlib, rgbdgmm, sys; \
p = pathlib.Path(rgbdgmm.__file__).parent; \
sys.exit(0 if p == pathlib.Path(sys.argv[1]) and 'scalar' in rgbdgmm.backends() else 'imported from %s' % p)" "${packages}")
