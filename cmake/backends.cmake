# The backends this build has, as one list. Each backend is its folder
# backends/<name>/include plus one line in the top CMakeLists.txt:
#
#   rgbdgmm_backend(<name> TAG <tag type in namespace rgbdgmm> [HEADER <include>] [LINK <targets>...])
#
# which defines the header-only target rgbdgmm_<name> (rgbdgmm::<name>) over
# that folder, linked to LINK (default rgbdgmm_core), exports and installs it,
# and records it. rgbdgmm_backend_list(), called once after every backend,
# then generates rgbdgmm/backends/all.hpp (from all.hpp.in): every backend's
# header and rgbdgmm::BuiltBackends, in registration order, so the first one
# registered is the reference the others are checked against; and the target
# rgbdgmm::backends carrying them all. The tool's dispatch, the tests and the
# bench iterate that list; for CMake code RGBDGMM_BACKENDS names it and the
# global properties RGBDGMM_BACKEND_<name>_TAG / _HEADER give each entry.

set_property(GLOBAL PROPERTY RGBDGMM_BACKENDS "")

function(rgbdgmm_backend name)
    cmake_parse_arguments(ARG "" "TAG;HEADER" "LINK" ${ARGN})
    if(NOT ARG_TAG)
        message(FATAL_ERROR "rgbdgmm_backend(${name}): TAG <the backend's tag type> is required")
    endif()
    if(NOT ARG_HEADER)
        set(ARG_HEADER rgbdgmm/backends/${name}.hpp)
    endif()
    if(NOT ARG_LINK)
        set(ARG_LINK rgbdgmm_core)
    endif()
    set(dir ${rgbdgmm_SOURCE_DIR}/backends/${name}/include)
    if(NOT EXISTS ${dir}/${ARG_HEADER})
        message(FATAL_ERROR "rgbdgmm_backend(${name}): ${dir}/${ARG_HEADER} does not exist (expected the backend's "
                            "header under backends/${name}/include, or HEADER <its path there>)")
    endif()
    add_library(rgbdgmm_${name} INTERFACE)
    target_include_directories(rgbdgmm_${name} INTERFACE $<BUILD_INTERFACE:${dir}>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(rgbdgmm_${name} INTERFACE ${ARG_LINK})
    if(RGBDGMM_INSTALL)
        install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    endif()
    set_property(GLOBAL APPEND PROPERTY RGBDGMM_BACKENDS ${name})
    set_property(GLOBAL PROPERTY RGBDGMM_BACKEND_${name}_TAG ${ARG_TAG})
    set_property(GLOBAL PROPERTY RGBDGMM_BACKEND_${name}_HEADER ${ARG_HEADER})
    set(RGBDGMM_EXPORTED ${RGBDGMM_EXPORTED} rgbdgmm_${name} PARENT_SCOPE)
endfunction()

function(rgbdgmm_backend_list)
    get_property(names GLOBAL PROPERTY RGBDGMM_BACKENDS)
    set(RGBDGMM_BACKEND_INCLUDES "")
    set(RGBDGMM_BACKEND_MACROS "")
    set(tags "")
    set(targets "")
    foreach(name IN LISTS names)
        get_property(tag GLOBAL PROPERTY RGBDGMM_BACKEND_${name}_TAG)
        get_property(header GLOBAL PROPERTY RGBDGMM_BACKEND_${name}_HEADER)
        string(TOUPPER ${name} upper)
        string(APPEND RGBDGMM_BACKEND_INCLUDES "#include \"${header}\"\n")
        string(APPEND RGBDGMM_BACKEND_MACROS "#define RGBDGMM_HAVE_BACKEND_${upper} 1\n")
        list(APPEND tags ${tag})
        list(APPEND targets rgbdgmm_${name})
    endforeach()
    list(JOIN tags ", " RGBDGMM_BACKEND_TAGS)
    set(include_dir ${rgbdgmm_BINARY_DIR}/generated/backend_list/include)
    configure_file(${rgbdgmm_SOURCE_DIR}/cmake/all.hpp.in ${include_dir}/rgbdgmm/backends/all.hpp @ONLY)
    add_library(rgbdgmm_backends INTERFACE)
    target_include_directories(rgbdgmm_backends INTERFACE $<BUILD_INTERFACE:${include_dir}>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(rgbdgmm_backends INTERFACE rgbdgmm_core ${targets})
    if(RGBDGMM_INSTALL)
        install(FILES ${include_dir}/rgbdgmm/backends/all.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/rgbdgmm/backends)
    endif()
    set(RGBDGMM_BACKENDS ${names} PARENT_SCOPE)
    set(RGBDGMM_EXPORTED ${RGBDGMM_EXPORTED} rgbdgmm_backends PARENT_SCOPE)
endfunction()
