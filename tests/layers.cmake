# The layers check: every target may include only its own headers and those of the targets it
# links (directly, or through their PUBLIC/INTERFACE links), as CMake propagates usage
# requirements. This writes the build's targets, sources and links to a manifest at configure
# time; tests/check_layers.py reads it with the compiler's dependency files after the build.
# Included last by the top-level CMakeLists.txt, once every target and its include root exist.

# A link list with aliases resolved to real names; entries CMake marks $<LINK_ONLY:...> (a
# static library's PRIVATE links) are prefixed "link-only:", as they carry no headers.
function(poise_resolve_links items out)
  set(resolved "")
  foreach(item IN LISTS items)
    set(prefix "")
    if(item MATCHES "^\\$<LINK_ONLY:(.*)>$")
      set(prefix "link-only:")
      set(item ${CMAKE_MATCH_1})
    endif()
    if(TARGET ${item})
      get_target_property(real ${item} ALIASED_TARGET)
      if(real)
        set(item ${real})
      endif()
      list(APPEND resolved "${prefix}${item}")
    endif()
  endforeach()
  set(${out} "${resolved}" PARENT_SCOPE)
endfunction()

poise_collect_targets(${PROJECT_SOURCE_DIR} poise_all_targets)
set(manifest "")
foreach(t IN LISTS poise_all_targets)
  get_target_property(type ${t} TYPE)
  if(NOT type MATCHES "^(EXECUTABLE|STATIC_LIBRARY|SHARED_LIBRARY|OBJECT_LIBRARY|INTERFACE_LIBRARY)$")
    continue()
  endif()
  get_target_property(src_dir ${t} SOURCE_DIR)
  get_target_property(bin_dir ${t} BINARY_DIR)
  get_target_property(sources ${t} SOURCES)
  get_target_property(iface_sources ${t} INTERFACE_SOURCES)
  # The headers the target owns: its include root's and its header sets'
  # (poise_stage_include_roots).
  get_target_property(header_set ${t} POISE_HEADERS)
  if(NOT header_set)
    set(header_set "")
  endif()
  get_target_property(links ${t} LINK_LIBRARIES)
  get_target_property(ilinks ${t} INTERFACE_LINK_LIBRARIES)
  foreach(v sources iface_sources links ilinks)
    if(NOT ${v})
      set(${v} "")
    endif()
  endforeach()
  poise_resolve_links("${links}" links)
  poise_resolve_links("${ilinks}" ilinks)
  string(APPEND manifest "target\t${t}\t${type}\t${src_dir}\t${bin_dir}\n"
    "sources\t${t}\t${sources};${iface_sources}\n"
    "headers\t${t}\t${header_set}\n"
    "links\t${t}\t${links}\n" "interface_links\t${t}\t${ilinks}\n")
endforeach()
file(WRITE ${CMAKE_BINARY_DIR}/poise_layers_manifest.txt "${manifest}")

find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layers
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/check_layers.py
    --manifest ${CMAKE_BINARY_DIR}/poise_layers_manifest.txt
    --source-dir ${PROJECT_SOURCE_DIR} --build-dir ${CMAKE_BINARY_DIR})
add_test(NAME layers_check_self_test
  COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/check_layers_test.py)
