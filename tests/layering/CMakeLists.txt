# The layering of docs/architecture.md, checked by building probes as if they were module
# sources (rtcal_layering_probe): one that must compile, and three that must fail for the reason
# named — the header is not found. They build in this tree, one at a time.
function(rtcal_layering_test name module source expect)
  rtcal_layering_probe(layering_${name} MODULE ${module} SOURCE ${source})
  add_test(NAME layering/${name}
    COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_${name})
  set_tests_properties(layering/${name} PROPERTIES LABELS layering RESOURCE_LOCK build_tree)
  if(expect STREQUAL "compiles")
    set_tests_properties(layering/${name} PROPERTIES FAIL_REGULAR_EXPRESSION "error:")
  else()
    # Passes only when the compiler says the header is missing (not on a syntax error, say), in
    # GCC's words or clang's.
    set_tests_properties(layering/${name} PROPERTIES
      PASS_REGULAR_EXPRESSION "${expect}(: No such file or directory|' file not found)")
  endif()
endfunction()

rtcal_layering_test(own_private_header adjust own_private_header.cc compiles)
rtcal_layering_test(foreign_private_header surface foreign_private_header.cc "io/project_tables.h")
rtcal_layering_test(upper_public_header surface upper_public_header.cc "rtcal/orient/resection.h")
rtcal_layering_test(undeclared_library surface undeclared_library.cc "opencv2/core.hpp")
