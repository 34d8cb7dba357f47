# concord_add_library(NAME): the static library concord_NAME (alias and exported name
# concord::NAME) from every .cpp below the calling directory, with every .h below it as its public
# header set. Headers keep their path from the source root (lib/laws/registry.h), in the build
# tree and when installed under include/concord (cmake/install.cmake).
function(concord_add_library name)
  cmake_parse_arguments(L "" "" "EXCLUDE_REGEX" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
  foreach(regex ${L_EXCLUDE_REGEX})
    list(FILTER sources EXCLUDE REGEX "${regex}")
    list(FILTER headers EXCLUDE REGEX "${regex}")
  endforeach()
  add_library(concord_${name} STATIC ${sources})
  add_library(concord::${name} ALIAS concord_${name})
  target_sources(concord_${name} PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES ${headers})
  # Position-independent code: a Python module (a shared object) can link the archives.
  set_target_properties(concord_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
  # A sanitized archive needs the sanitizer runtimes wherever it is linked (CONCORD_SANITIZE),
  # and code that includes its headers must be compiled the same way: Eigen allocates by hand
  # under __SANITIZE_ADDRESS__, so an unsanitized caller would free what it did not allocate.
  if(CONCORD_SANITIZE_LINK_FLAGS)
    target_compile_options(concord_${name} INTERFACE ${CONCORD_SANITIZE_COMPILE_FLAGS})
    target_link_options(concord_${name} INTERFACE ${CONCORD_SANITIZE_LINK_FLAGS})
  endif()
endfunction()
