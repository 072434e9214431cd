# docs/manual.md holds the field tables that gen_manual_fields prints,
# between "<!-- BEGIN ITEM FIELDS -->" and "<!-- END ITEM FIELDS -->".
#   cmake -DGEN=<gen_manual_fields> -DMANUAL=<docs/manual.md> [-DUPDATE=ON] -P check_manual.cmake
# SPDX-License-Identifier: GPL-2.0-or-later
execute_process(COMMAND ${GEN} OUTPUT_VARIABLE tables RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "${GEN} failed (${rc})")
endif()
file(READ ${MANUAL} text)
set(begin "<!-- BEGIN ITEM FIELDS -->\n")
set(end "<!-- END ITEM FIELDS -->")
string(FIND "${text}" "${begin}" b)
string(FIND "${text}" "${end}" e)
if(b EQUAL -1 OR e EQUAL -1 OR e LESS b)
  message(FATAL_ERROR "${MANUAL}: the BEGIN/END ITEM FIELDS markers are missing")
endif()
string(LENGTH "${begin}" blen)
math(EXPR start "${b} + ${blen}")
math(EXPR len "${e} - ${start}")
string(SUBSTRING "${text}" ${start} ${len} current)
if(current STREQUAL tables)
  message(STATUS "${MANUAL}: the item field tables are up to date")
elseif(UPDATE)
  string(SUBSTRING "${text}" 0 ${start} head)
  string(SUBSTRING "${text}" ${e} -1 tail)
  file(WRITE ${MANUAL} "${head}${tables}${tail}")
  message(STATUS "${MANUAL}: item field tables updated")
else()
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/manual_fields.md "${tables}")
  message(FATAL_ERROR "${MANUAL}: the item field tables differ from include/eom/eom_items.h "
    "(expected text in ${CMAKE_CURRENT_BINARY_DIR}/manual_fields.md); "
    "run: cmake --build BUILD --target update-manual")
endif()
