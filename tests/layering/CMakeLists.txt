# The configure-time layering checks (cmake/Layering.cmake), run on a stand-in target graph: the
# real graph passes, and each forbidden edge is refused with a message naming both ends.
set(_project ${CMAKE_CURRENT_SOURCE_DIR}/project)
function(layering_case name leak expect)
  add_test(NAME Layering.${name}
    COMMAND ${CMAKE_COMMAND} -S ${_project} -B ${CMAKE_CURRENT_BINARY_DIR}/${name} -DLEAK=${leak})
  set_tests_properties(Layering.${name} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${expect}")
endfunction()

layering_case(RealGraphPasses "" "layering: clean")
layering_case(ControlLinkingSimIsRefused "toponav_control>toponav::sim"
  "target 'toponav_control' links toponav(_|::)sim")
# Indirect: map reaches assets through a leak one level down.
layering_case(IndirectAssetsIsRefused "toponav_perception>toponav::assets"
  "target 'toponav_perception' links toponav(_|::)assets")
layering_case(LearningLinkingSessionIsRefused "toponav_learning>toponav::session"
  "target 'toponav_learning' links toponav(_|::)session")
layering_case(CoreLinkingQtIsRefused "toponav_sim>Qt6::Widgets" "target 'toponav_sim' links Qt6")
