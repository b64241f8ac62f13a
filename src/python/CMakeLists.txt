# python: the compiled module pistongap._core (pybind11) over the app layer, and the package
# in the build tree: build/<preset>/python/pistongap holds links to python/pistongap's
# files beside the module, so that PYTHONPATH=build/<preset>/python imports the whole
# package and edits to the Python files need no rebuild (docs/python.md).
pybind11_add_module(pg_python MODULE NO_EXTRAS module.cpp)
target_link_libraries(pg_python PRIVATE pg_app pg_study pg_sim fmt::fmt nlohmann_json::nlohmann_json)
pg_target_defaults(pg_python)
set(package_dir ${PISTONGAP_PYTHON_BUILD_DIR}/pistongap)
set_target_properties(pg_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
file(MAKE_DIRECTORY ${package_dir})
file(GLOB package_entries RELATIVE ${PROJECT_SOURCE_DIR}/python/pistongap
     ${PROJECT_SOURCE_DIR}/python/pistongap/*)
foreach(entry IN LISTS package_entries)
  if(NOT entry STREQUAL "__pycache__")
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/python/pistongap/${entry} ${package_dir}/${entry}
         SYMBOLIC)
  endif()
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/pistongap)
install(TARGETS pg_python LIBRARY DESTINATION ${PISTONGAP_PYTHON_SITE}/pistongap)
