# Helpers shared by the subsystem CMakeLists.

set_property(GLOBAL PROPERTY TOPONAV_CORE_TARGETS "")

# toponav_core_library(<name> SOURCES ... DEPS ...): one target per core subsystem,
# namespace toponav::<name>. Registered so that the Qt check can inspect it.
function(toponav_core_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(toponav_${name} STATIC ${ARG_SOURCES})
  add_library(toponav::${name} ALIAS toponav_${name})
  target_include_directories(toponav_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(toponav_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_property(GLOBAL APPEND PROPERTY TOPONAV_CORE_TARGETS toponav_${name})
endfunction()

# Walks the link closure of a target and collects every target name it reaches.
function(_toponav_link_closure tgt out)
  set(seen "")
  set(todo ${tgt})
  while(todo)
    list(POP_FRONT todo cur)
    if(cur IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${cur})
    if(TARGET ${cur})
      get_target_property(aliased ${cur} ALIASED_TARGET)
      if(aliased)
        list(APPEND todo ${aliased})
      endif()
      foreach(prop LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
        get_target_property(libs ${cur} ${prop})
        if(libs)
          foreach(l ${libs})
            string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" l "${l}")
            list(APPEND todo ${l})
          endforeach()
        endif()
      endforeach()
    endif()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

# DESIGN.md: core targets never link Qt. Fails the configure if one does.
function(toponav_check_core_has_no_qt)
  get_property(core GLOBAL PROPERTY TOPONAV_CORE_TARGETS)
  foreach(t ${core})
    _toponav_link_closure(${t} closure)
    foreach(dep ${closure})
      if(dep MATCHES "^Qt[0-9]*::" OR dep MATCHES "Qt[0-9]*(Core|Gui|Widgets)" OR dep MATCHES "QCustomPlot")
        message(FATAL_ERROR "core target '${t}' links Qt (${dep}); core/ must stay Qt-free (DESIGN.md)")
      endif()
    endforeach()
  endforeach()
endfunction()

# toponav_test(<name> SOURCES ... DEPS ... LABELS ...): one GoogleTest executable, every test
# case registered with ctest under the given labels.
include(GoogleTest)
find_package(GTest REQUIRED)
function(toponav_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS;ENV" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "${ARG_LABELS}" ENVIRONMENT "QT_QPA_PLATFORM=offscreen;${ARG_ENV}"
    DISCOVERY_TIMEOUT 60)
endfunction()
