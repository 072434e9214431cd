# The C example of README.md compiles (C11, pedantic, no warnings), links
# and runs.   cmake -DCC=... -DREADME=... -DINCLUDE=... -DLIBDIR=... -DWORK=... -P
file(READ ${README} text)
string(FIND "${text}" "## A C example" a)
string(SUBSTRING "${text}" ${a} -1 text)
string(FIND "${text}" "```c\n" b)
math(EXPR b "${b} + 5")
string(SUBSTRING "${text}" ${b} -1 text)
string(FIND "${text}" "```" e)
string(SUBSTRING "${text}" 0 ${e} code)
file(MAKE_DIRECTORY ${WORK})
file(WRITE ${WORK}/readme_example.c "${code}")
execute_process(COMMAND ${CC} -std=c11 -Wall -Wextra -pedantic -Werror ${WORK}/readme_example.c
                -I${INCLUDE} -L${LIBDIR} -leom -lm -Wl,-rpath,${LIBDIR} -o ${WORK}/readme_example
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the README's C example does not compile")
endif()
execute_process(COMMAND ${WORK}/readme_example RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "the README's C example exited with ${rc}")
endif()
