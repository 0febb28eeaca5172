# The modules of rtcal as build targets (docs/architecture.md has the table and the reasons).
#
# Every module is an object library `rtcal_mod_<name>` compiled once and linked into the shared
# libraries: `librtcal` (all modules, target rtcal::rtcal) and the components
# (`librtcal_range`: the closure of the range module, target rtcal::range). What keeps the
# layering is the include path: a module sees
#   - its own private headers (src/<dir>/*.h, as "<dir>/<file>.h"),
#   - its own public headers and those of the modules it DEPENDS on (rtcal/<dir>/<file>.h),
#   - the third-party headers of the LIBS it links,
# and nothing else. Each module's headers are staged into the build tree as links, one staging
# root per module, so that `-I` can name one module's headers without the others'. Including a
# header of a module not declared as a dependency, or another module's private header, is a
# "No such file" compile error (tests/layering checks that it is).

set(RTCAL_STAGE_DIR "${PROJECT_BINARY_DIR}/rtcal-headers")

# Links `dir/file` for each of `headers` (paths relative to `source_dir`) under `stage_root`.
function(_rtcal_stage_headers stage_root dir source_dir)
  foreach(header ${ARGN})
    set(link "${stage_root}/${dir}/${header}")
    get_filename_component(link_dir "${link}" DIRECTORY)
    file(MAKE_DIRECTORY "${link_dir}")
    file(CREATE_LINK "${source_dir}/${header}" "${link}" SYMBOLIC)
  endforeach()
endfunction()

# rtcal_module(<name> [DIR <folder>] [HEADERS <public headers…>] SOURCES <files…>
#              [DEPENDS <rtcal modules…>] [LIBS <private third-party targets…>]
#              [PUBLIC_LIBS <third-party targets whose types are in public headers>])
#
# <name>: the module (target rtcal_mod_<name>). DIR: its folder under include/rtcal/ and src/, when a
# folder holds two targets (io: the toolkit and the formats). HEADERS: the public headers of
# include/rtcal/<DIR>/ that this target owns; by default all of them. The folder's private
# headers (src/<DIR>/*.h) are visible to every target of that folder.
function(rtcal_module name)
  cmake_parse_arguments(ARG "" "DIR" "HEADERS;SOURCES;DEPENDS;LIBS;PUBLIC_LIBS" ${ARGN})
  if(NOT ARG_DIR)
    set(ARG_DIR ${name})
  endif()
  set(public_dir "${PROJECT_SOURCE_DIR}/include/rtcal/${ARG_DIR}")
  set(private_dir "${PROJECT_SOURCE_DIR}/src/${ARG_DIR}")
  if(NOT DEFINED ARG_HEADERS)
    file(GLOB ARG_HEADERS CONFIGURE_DEPENDS RELATIVE "${public_dir}" "${public_dir}/*.h")
  endif()
  file(GLOB private_headers CONFIGURE_DEPENDS RELATIVE "${private_dir}" "${private_dir}/*.h")

  set(target rtcal_mod_${name})
  list(TRANSFORM ARG_SOURCES PREPEND "${private_dir}/")
  add_library(${target} OBJECT ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)

  set(public_stage "${RTCAL_STAGE_DIR}/public/${name}")
  set(private_stage "${RTCAL_STAGE_DIR}/private/${ARG_DIR}")
  file(REMOVE_RECURSE "${public_stage}")
  _rtcal_stage_headers("${public_stage}" "rtcal/${ARG_DIR}" "${public_dir}" ${ARG_HEADERS})
  _rtcal_stage_headers("${private_stage}" "${ARG_DIR}" "${private_dir}" ${private_headers})
  target_include_directories(${target}
    PUBLIC "$<BUILD_INTERFACE:${public_stage}>"
    PRIVATE "${private_stage}")

  foreach(dependency ${ARG_DEPENDS})
    if(NOT TARGET rtcal_mod_${dependency})
      message(FATAL_ERROR "rtcal module ${name} depends on ${dependency}, which is not defined "
                          "before it (src/CMakeLists.txt adds the modules bottom-up)")
    endif()
    target_link_libraries(${target} PUBLIC rtcal_mod_${dependency})
  endforeach()
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE fmt::fmt ${ARG_LIBS})
  rtcal_target_warnings(${target})
  # The fuzz preset: libFuzzer's coverage guidance in the modules that hold readers only. Its
  # comparison tracing slows numeric code several times over (a quadric fit test took 12 minutes
  # with every module traced), and what the fuzzers explore is parsing, not adjustment.
  if(RTCAL_FUZZ AND name IN_LIST RTCAL_FUZZ_COVERAGE_MODULES)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()

  set_property(GLOBAL APPEND PROPERTY RTCAL_MODULES ${name})
  set_property(GLOBAL PROPERTY RTCAL_MODULE_DEPENDS_${name} ${ARG_DEPENDS})
  set_property(GLOBAL PROPERTY RTCAL_MODULE_PRIVATE_STAGE_${name} "${private_stage}")
  set_property(GLOBAL APPEND PROPERTY RTCAL_HEADER_DIRS ${ARG_DIR})
  foreach(header ${ARG_HEADERS})
    get_property(owner GLOBAL PROPERTY RTCAL_HEADER_OWNER_${ARG_DIR}/${header})
    if(owner)
      message(FATAL_ERROR "include/rtcal/${ARG_DIR}/${header} is claimed by rtcal modules "
                          "${owner} and ${name}")
    endif()
    set_property(GLOBAL PROPERTY RTCAL_HEADER_OWNER_${ARG_DIR}/${header} ${name})
  endforeach()
endfunction()

# Every public header belongs to exactly one module target: a header that none claims would be
# visible to nobody but the programs linking librtcal.
function(rtcal_check_headers_claimed)
  get_property(dirs GLOBAL PROPERTY RTCAL_HEADER_DIRS)
  list(REMOVE_DUPLICATES dirs)
  foreach(dir ${dirs})
    file(GLOB headers CONFIGURE_DEPENDS RELATIVE "${PROJECT_SOURCE_DIR}/include/rtcal/${dir}"
         "${PROJECT_SOURCE_DIR}/include/rtcal/${dir}/*.h")
    foreach(header ${headers})
      get_property(owner GLOBAL PROPERTY RTCAL_HEADER_OWNER_${dir}/${header})
      if(NOT owner)
        message(FATAL_ERROR "include/rtcal/${dir}/${header} belongs to no rtcal module target "
                            "(src/CMakeLists.txt: add it to one HEADERS list)")
      endif()
    endforeach()
  endforeach()
endfunction()

# The modules `roots` need (ALL: every module), themselves included, in the order they were defined.
function(rtcal_module_closure out_var)
  set(pending ${ARGN})
  if(pending STREQUAL "ALL")
    get_property(pending GLOBAL PROPERTY RTCAL_MODULES)
  endif()
  set(closure "")
  while(pending)
    list(POP_FRONT pending module)
    if(NOT module IN_LIST closure)
      list(APPEND closure ${module})
      get_property(dependencies GLOBAL PROPERTY RTCAL_MODULE_DEPENDS_${module})
      list(APPEND pending ${dependencies})
    endif()
  endwhile()
  get_property(all GLOBAL PROPERTY RTCAL_MODULES)
  set(ordered "")
  foreach(module ${all})
    if(module IN_LIST closure)
      list(APPEND ordered ${module})
    endif()
  endforeach()
  set(${out_var} ${ordered} PARENT_SCOPE)
endfunction()

# rtcal_shared_library(<target> <export name> MODULES <roots…> [BASE <library>]): a shared
# library of the modules `roots` need. Its build-tree include path is those modules' staged
# headers only, so a program built against a component in this tree cannot use a header whose
# code the library lacks. With BASE (a library made by this function before), the modules the base
# holds stay in it: this library links it (publicly) instead of holding a copy.
function(rtcal_shared_library target export_name)
  cmake_parse_arguments(ARG "" "BASE" "MODULES" ${ARGN})
  rtcal_module_closure(modules ${ARG_MODULES})
  set_property(GLOBAL PROPERTY RTCAL_LIBRARY_MODULES_${target} ${modules})
  if(ARG_BASE)
    get_property(base_modules GLOBAL PROPERTY RTCAL_LIBRARY_MODULES_${ARG_BASE})
    if(NOT base_modules)
      message(FATAL_ERROR "rtcal library ${target}: its base ${ARG_BASE} is not an rtcal library "
                          "defined before it")
    endif()
    list(REMOVE_ITEM modules ${base_modules})
  endif()
  add_library(${target} SHARED)
  add_library(rtcal::${export_name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    EXPORT_NAME ${export_name})
  foreach(module ${modules})
    # Linked directly, an object library's objects go into the library (a dependency's objects
    # would not, hence the closure).
    target_link_libraries(${target} PRIVATE rtcal_mod_${module})
    target_include_directories(${target} INTERFACE
      "$<BUILD_INTERFACE:${RTCAL_STAGE_DIR}/public/${module}>")
  endforeach()
  target_include_directories(${target} INTERFACE
    "$<BUILD_INTERFACE:${RTCAL_GENERATED_INCLUDE_DIR}>"
    "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  # Public dependency: Eigen's types appear in rtcal's headers.
  target_link_libraries(${target} PUBLIC Eigen3::Eigen ${ARG_BASE})
  target_compile_features(${target} INTERFACE cxx_std_17)
endfunction()

# rtcal_layering_probe(<name> MODULE <module> SOURCE <file>): an object library, left out of
# `all`, that compiles <file> as if it were a source of <module> (same include path, same
# dependencies). tests/layering builds probes that must and must not compile.
function(rtcal_layering_probe name)
  cmake_parse_arguments(ARG "" "MODULE;SOURCE" "" ${ARGN})
  get_property(private_stage GLOBAL PROPERTY RTCAL_MODULE_PRIVATE_STAGE_${ARG_MODULE})
  add_library(${name} OBJECT EXCLUDE_FROM_ALL ${ARG_SOURCE})
  target_include_directories(${name} PRIVATE "${private_stage}")
  target_link_libraries(${name} PRIVATE rtcal_mod_${ARG_MODULE} fmt::fmt)
endfunction()
