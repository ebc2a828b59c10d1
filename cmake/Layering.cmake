# Configure-time layering checks (DESIGN.md, "Architecture"). Included by Toponav.cmake and by
# the layering tests' small projects, so it must need no compiler and no package.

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

# toponav_forbid_links(TARGETS ... MATCHING <regex> WHY <text>): fails the configure when the
# link closure of one of TARGETS reaches a library whose name matches the regex.
function(toponav_forbid_links)
  cmake_parse_arguments(ARG "" "MATCHING;WHY" "TARGETS" ${ARGN})
  foreach(t ${ARG_TARGETS})
    if(NOT TARGET ${t})
      continue()
    endif()
    _toponav_link_closure(${t} closure)
    foreach(dep ${closure})
      if(NOT dep STREQUAL t AND dep MATCHES "${ARG_MATCHING}")
        message(FATAL_ERROR "target '${t}' links ${dep}; ${ARG_WHY}")
      endif()
    endforeach()
  endforeach()
endfunction()

# DESIGN.md: core targets never link Qt.
function(toponav_check_core_has_no_qt)
  get_property(core GLOBAL PROPERTY TOPONAV_CORE_TARGETS)
  toponav_forbid_links(TARGETS ${core}
    MATCHING "^Qt[0-9]*::|Qt[0-9]*(Core|Gui|Widgets)|QCustomPlot"
    WHY "core/ must stay Qt-free (DESIGN.md)")
endfunction()

# The agent stack sees the world only through Observation: it never links the simulator, the
# asset loaders, the renderer or physics, nor the layers built on top of it.
set(TOPONAV_AGENT_STACK toponav_perception toponav_localization toponav_map toponav_control
    toponav_learning)
function(toponav_check_agent_stack)
  toponav_forbid_links(TARGETS ${TOPONAV_AGENT_STACK}
    MATCHING "^toponav(_|::)(sim|assets|experiment|session)$|OSMESA|OSMesa|Bullet|^Qt"
    WHY "the agent stack (perception, localization, map, control, learning) must not reach the simulator, assets, experiment or session layers (DESIGN.md)")
endfunction()
