# Man pages (docs/install.md): each made at build time from its template here and the sources
# that hold the text, so none can go stale: the programs' own CLI11 definitions (their --help)
# for OPTIONS and COMMANDS, the parameter table (as docs/config.md) for gazed.yaml(5).
# gen_man.py writes them gzip -9n, as Debian installs man pages.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

add_executable(gazed-params-roff params_roff.cpp)
target_link_libraries(gazed-params-roff PRIVATE gazed::config gazed_warnings)

# string(TIMESTAMP) takes $SOURCE_DATE_EPOCH when set (reproducible builds).
string(TIMESTAMP gazed_man_date "%Y-%m-%d" UTC)
set(gazed_man_pages)
# gazed_man(NAME SECTION [PROGRAM target] [ARGS ...]): NAME.SECTION.gz from NAME.SECTION.in.
function(gazed_man name section)
  cmake_parse_arguments(arg "" "PROGRAM" "ARGS" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${name}.${section}.gz)
  set(tmpl ${CMAKE_CURRENT_SOURCE_DIR}/${name}.${section}.in)
  set(cmd ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_man.py --template ${tmpl} --output ${out}
          --version ${PROJECT_VERSION} --date ${gazed_man_date}
          --replace ${CMAKE_BINARY_DIR}/daemon/gazed=/usr/bin/gazed ${arg_ARGS})
  set(deps ${tmpl} ${CMAKE_CURRENT_SOURCE_DIR}/gen_man.py)
  if(arg_PROGRAM)
    list(APPEND cmd --program $<TARGET_FILE:${arg_PROGRAM}>)
    list(APPEND deps ${arg_PROGRAM})
  endif()
  add_custom_command(OUTPUT ${out} COMMAND ${cmd} DEPENDS ${deps} VERBATIM
    COMMENT "man page ${name}(${section})")
  install(FILES ${out} DESTINATION ${CMAKE_INSTALL_MANDIR}/man${section})
  set(gazed_man_pages ${gazed_man_pages} ${out} PARENT_SCOPE)
endfunction()

gazed_man(gazed 8 PROGRAM gazed)
gazed_man(gazectl 1 PROGRAM gazectl)
gazed_man(gazesim 1 PROGRAM gazesim ARGS --command serve)
gazed_man(gazereplay 1 PROGRAM gazereplay)
gazed_man(gazekin 1 PROGRAM gazekin)
gazed_man(gazed.yaml 5 ARGS --insert PARAMETERS=$<TARGET_FILE:gazed-params-roff>)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/gazed.yaml.5.gz DEPENDS gazed-params-roff APPEND)
# gazesim-serve is `gazesim serve`: its page is gazesim's (a link, as Debian makes them).
file(CREATE_LINK gazesim.1.gz ${CMAKE_CURRENT_BINARY_DIR}/gazesim-serve.1.gz SYMBOLIC)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gazesim-serve.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
add_custom_target(man ALL DEPENDS ${gazed_man_pages})
