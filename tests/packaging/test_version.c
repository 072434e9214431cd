/* Versions: the header's macros, the linked library's eom_version_number()
 * and eom_version_string(), and CMake's PROJECT_VERSION (EOM_PROJECT_VERSION,
 * passed by tests/packaging/CMakeLists.txt) all agree.
 * SPDX-License-Identifier: GPL-2.0-or-later
 */
#include <eom/eom.h>

#include <stdio.h>
#include <stdlib.h>

#include "test_util.h"

int main(void)
{
    CHECK(EOM_VERSION_NUMBER ==
          EOM_VERSION_MAJOR * 1000000 + EOM_VERSION_MINOR * 1000 + EOM_VERSION_PATCH);
    CHECK_MSG(eom_version_number() == EOM_VERSION_NUMBER, "library %d, header %d",
              eom_version_number(), EOM_VERSION_NUMBER);
    const char *s = eom_version_string();
    CHECK(s != NULL);
    CHECK_MSG(s && strcmp(s, EOM_VERSION_STRING) == 0, "library \"%s\", header \"%s\"",
              s ? s : "(null)", EOM_VERSION_STRING);
    char composed[64];
    snprintf(composed, sizeof composed, "%d.%d.%d", EOM_VERSION_MAJOR, EOM_VERSION_MINOR,
             EOM_VERSION_PATCH);
    CHECK_MSG(strcmp(composed, EOM_VERSION_STRING) == 0, "macros give %s, string is %s",
              composed, EOM_VERSION_STRING);
    CHECK_MSG(strcmp(EOM_PROJECT_VERSION, EOM_VERSION_STRING) == 0,
              "CMake PROJECT_VERSION %s, EOM_VERSION_STRING %s", EOM_PROJECT_VERSION,
              EOM_VERSION_STRING);
    /* the soname follows the major version: the test links libeom.so.MAJOR */
    CHECK(EOM_SOVERSION == EOM_VERSION_MAJOR);
    /* every status code has its text; unknown ones too */
    for (int c = EOM_OK; c >= EOM_ERR_UNSUPPORTED; c--)
        CHECK_MSG(eom_strerror(c) && eom_strerror(c)[0], "status %d", c);
    CHECK(eom_strerror(1000) != NULL);
    return test_summary("packaging_version");
}
